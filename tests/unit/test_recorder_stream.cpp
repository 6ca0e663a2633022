// Recorder streaming (recorder.hpp): rows appended by the tick reach the CSV file from the
// writer thread, exactly as appended, in whole lines; appending allocates nothing (counted
// over every thread, the writer's included, while it writes).
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "test_support.hpp"
#include "zmpctl/host/log_table.hpp"
#include "zmpctl/host/recorder.hpp"

using namespace zmpctl;

TEST_CASE("a streamed recorder writes every row as appended, allocation-free, whole lines while running") {
  const auto dir = test::temp_dir("recorder-stream");
  const std::size_t n = 20000;
  Recorder rec({"t", "phase", "x", "y"}, n);
  rec.set_labels(1, {"stand", "step"});
  rec.allocate();
  rec.stream_to(dir / "log.csv", 0.002);
  long allocations = 0;
  std::size_t appended = 0;
  {
    const test::AllocationCounter counter;
    for (std::size_t i = 0; i < n; ++i) {
      double* row = rec.next_row();
      if (!row) break;
      ++appended;
      row[0] = 1e-3 * static_cast<double>(i);
      row[1] = static_cast<double>(i % 2);
      row[2] = std::sin(0.01 * static_cast<double>(i));
      row[3] = i % 7 == 0 ? NAN : -static_cast<double>(i) * 1e5;
      if (i % 2000 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // let the writer run
    }
    allocations = counter.count();
  }
  REQUIRE(appended == n);
  CHECK(allocations == 0);
  rec.close();
  CHECK(rec.rows_written() == n);
  const LogTable t = LogTable::read_csv(dir / "log.csv");
  REQUIRE(t.rows() == n);
  const auto& tt = t.values("t");
  const auto& x = t.values("x");
  const auto& y = t.values("y");
  for (std::size_t i = 0; i < n; i += 97) {
    CHECK(tt[i] == doctest::Approx(1e-3 * static_cast<double>(i)).epsilon(1e-9));
    CHECK(x[i] == doctest::Approx(std::sin(0.01 * static_cast<double>(i))).epsilon(1e-9));
    if (i % 7 == 0) CHECK(std::isnan(y[i]));
    else CHECK(y[i] == doctest::Approx(-static_cast<double>(i) * 1e5).epsilon(1e-9));
  }
}
