// compare library, signal math: hand-made logs with known signals; every expected number is
// worked out by hand in the comments, not by the code under test.
#include <doctest/doctest.h>

#include <cmath>

#include "zmpctl/compare/compare.hpp"

using namespace zmpctl;
using namespace zmpctl::compare;

namespace {

// Two logs on the same 0.1 s grid (zmpctl log layout, only the columns used here).
//   cop: A 10 mm everywhere except NaN at t = 0 (flight); B 12 mm, NaN at t = 0.2 and 0.3.
//   phi: A = t, B = t/2.
const char* kLogA =
    "t,phase,support,cop,phi\n"
    "0,stand,none,nan,0\n"
    "0.1,stand,double,0.010,0.1\n"
    "0.2,stand,double,0.010,0.2\n"
    "0.3,step,right,0.010,0.3\n"
    "0.4,step,right,0.010,0.4\n";
const char* kLogB =
    "t,phase,support,cop,phi\n"
    "0,stand,double,0.012,0\n"
    "0.1,stand,double,0.012,0.05\n"
    "0.2,stand,double,nan,0.1\n"
    "0.3,stand,right,nan,0.15\n"
    "0.4,step,right,0.012,0.2\n";

}  // namespace

TEST_CASE("compare: constant offset — RMS, max, normalised RMS and NaN samples skipped and counted") {
  const LogTable a = LogTable::parse_csv(kLogA, "a.csv"), b = LogTable::parse_csv(kLogB, "b.csv");
  const Difference d = difference(series(a, "cop"), series(b, "cop"));
  // Stamps 0 … 0.4; NaN in A at 0, in B at 0.2 and 0.3: 3 skipped, 2 compared (t = 0.1, 0.4).
  REQUIRE(d.t_s.size() == 5);
  CHECK_FALSE(d.interpolated);
  CHECK(d.skipped_nan == 3);
  const Stats s = statistics(d, signal_floor("cop"));
  CHECK(s.compared == 2);
  CHECK(s.skipped_nan == 3);
  // A − B = −2 mm at both: RMS = max = 2 mm, first max at t = 0.1.
  CHECK(s.rms == doctest::Approx(0.002).epsilon(1e-12));
  CHECK(s.max_abs == doctest::Approx(0.002).epsilon(1e-12));
  CHECK(s.t_max_s == doctest::Approx(0.1));
  // Both signals are flat (peak-to-peak 0), so the scale is the cop floor 1e-4 m: 0.002/1e-4 = 20.
  CHECK(s.scale == doctest::Approx(1e-4));
  CHECK(s.nrms == doctest::Approx(20.0).epsilon(1e-9));
  // Floor band only: 2 mm > 0.1 mm from the first compared stamp, 0.1 s.
  const BandCheck c = check_band(d, Band{signal_floor("cop"), 4.0, {}});
  CHECK(c.first_exit_t_s == doctest::Approx(0.1));
  CHECK(c.outside == 2);
  CHECK_FALSE(c.agree());
}

TEST_CASE("compare: ramp — RMS, normalised RMS by the range, and the band from the self-check envelope") {
  const LogTable a = LogTable::parse_csv(kLogA, "a.csv"), b = LogTable::parse_csv(kLogB, "b.csv");
  const Difference d = difference(series(a, "phi"), series(b, "phi"));
  // A − B = t/2 = 0, .05, .1, .15, .2. RMS = sqrt((0 + .0025 + .01 + .0225 + .04)/5) = sqrt(.015).
  const Stats s = statistics(d, signal_floor("phi"));
  CHECK(s.compared == 5);
  CHECK(s.skipped_nan == 0);
  CHECK(s.rms == doctest::Approx(std::sqrt(0.015)).epsilon(1e-12));
  CHECK(s.max_abs == doctest::Approx(0.2).epsilon(1e-12));
  CHECK(s.t_max_s == doctest::Approx(0.4));
  // Scale = max(ptp A = 0.4, ptp B = 0.2) = 0.4: nrms = 0.1224745/0.4 = 0.3061862.
  CHECK(s.scale == doctest::Approx(0.4));
  CHECK(s.nrms == doctest::Approx(0.3061862).epsilon(1e-6));

  // A's own step-size error |A(h) − A(h/2)| = 0, .02, .01, .06, 0 → running max 0, .02, .02, .06, .06;
  // k = 4: band = 1e-4 (floor), .08, .08, .24, .24. |A − B| = 0, .05, .1, .15, .2: outside only at
  // t = 0.2 (.1 > .08).
  const char* half = "t,phi\n0,0\n0.1,0.08\n0.2,0.21\n0.3,0.24\n0.4,0.4\n";
  const LogTable ah = LogTable::parse_csv(half, "a_half.csv");
  const Envelope e(difference(series(a, "phi"), series(ah, "phi")));
  CHECK(e.at(0.0) == doctest::Approx(0.0));
  CHECK(e.at(0.15) == doctest::Approx(0.02));
  CHECK(e.at(0.3) == doctest::Approx(0.06));
  CHECK(e.at(5.0) == doctest::Approx(0.06));  // after the last sample: the overall max
  CHECK(e.at(-1.0) == 0.0);                   // before the first
  const BandCheck c = check_band(d, Band{signal_floor("phi"), 4.0, {&e}});
  CHECK(c.outside == 1);
  CHECK(c.first_exit_t_s == doctest::Approx(0.2));
  CHECK(c.band_at_end == doctest::Approx(0.24));
  // With k = 8 the band is .16 at t = 0.1–0.2: |A − B| never leaves it.
  CHECK(check_band(d, Band{signal_floor("phi"), 8.0, {&e}}).agree());
  // The larger of two engines' envelopes sets the band.
  const Envelope zero(difference(series(a, "phi"), series(a, "phi")));
  CHECK(zero.max() == 0.0);
  CHECK(check_band(d, Band{signal_floor("phi"), 4.0, {&zero, &e}}).outside == 1);
}

TEST_CASE("compare: different grids — the sparser one sets the stamps, the other is interpolated linearly") {
  // A every 0.1 s, value 2t; B every 0.15 s, value t. Overlap [0, 0.3]; B is sparser, so the
  // stamps are 0, 0.15, 0.3. A(0.15) = (0.2 + 0.4)/2 = 0.3 (linear between 0.1 and 0.2), A(0.3) = 0.6.
  // A − B = 0, 0.15, 0.3: RMS = sqrt((0 + .0225 + .09)/3) = sqrt(.0375).
  const LogTable a = LogTable::parse_csv("t,q.hip\n0,0\n0.1,0.2\n0.2,0.4\n0.3,0.6\n0.4,0.8\n", "a.csv");
  const LogTable b = LogTable::parse_csv("t,q.hip\n0,0\n0.15,0.15\n0.3,0.3\n", "b.csv");
  const Difference d = difference(series(a, "q.hip"), series(b, "q.hip"));
  REQUIRE(d.t_s.size() == 3);
  CHECK(d.interpolated);
  CHECK(d.t_begin_s == doctest::Approx(0.0));
  CHECK(d.t_end_s == doctest::Approx(0.3));
  CHECK(d.a[1] == doctest::Approx(0.3));
  CHECK(d.b[1] == doctest::Approx(0.15));
  CHECK(statistics(d, 1e-4).rms == doctest::Approx(std::sqrt(0.0375)).epsilon(1e-12));
  // A NaN next to an interpolated stamp makes that stamp NaN (skipped), never a made-up value.
  const LogTable an = LogTable::parse_csv("t,q.hip\n0,0\n0.1,0.2\n0.2,nan\n0.3,0.6\n0.4,0.8\n", "an.csv");
  const Difference dn = difference(series(an, "q.hip"), series(b, "q.hip"));
  CHECK(dn.skipped_nan == 1);
  CHECK(std::isnan(dn.diff[1]));
  // A run that stopped early (a fall) is compared over the time both cover.
  const LogTable shorter = LogTable::parse_csv("t,q.hip\n0,0\n0.1,0.1\n0.2,0.2\n", "s.csv");
  const Difference ds = difference(series(a, "q.hip"), series(shorter, "q.hip"));
  CHECK(ds.t_end_s == doctest::Approx(0.2));
  CHECK(ds.t_s.size() == 3);
  CHECK_FALSE(ds.interpolated);
}

TEST_CASE("compare: LogTable keeps labels, reads nan, and names the file and line of a bad row") {
  const LogTable a = LogTable::parse_csv(kLogA, "a.csv");
  CHECK(a.rows() == 5);
  CHECK(a.text("support").at(3) == "right");
  CHECK(a.text("cop").empty());  // numeric column (nan is a number)
  CHECK(std::isnan(a.values("cop")[0]));
  CHECK_THROWS_WITH(LogTable::parse_csv("t,cop\n0,1\n0.1\n", "bad.csv"),
                    doctest::Contains("bad.csv: line 3: 1 cells, expected 2"));
  CHECK_THROWS_WITH(LogTable::parse_csv("t,t\n0,1\n", "dup.csv"), doctest::Contains("duplicate column \"t\""));
  CHECK_THROWS_WITH(LogTable::read_csv("/nonexistent/log.csv"), doctest::Contains("/nonexistent/log.csv: cannot open"));
}
