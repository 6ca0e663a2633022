#pragma once
/// @file Cross-engine comparison: the math behind `zmpctl compare` (docs/compare.md).
///
/// Signals (cop, phi, com_x, q.*, tau.*, f.* of log.csv) of two sources — two backends, or a
/// backend and an external reference time series — are put on common time stamps (the
/// sparser source's, within the time both cover; the other is interpolated linearly where
/// its stamps differ). Samples where either value is NaN (the CoP in flight) are skipped
/// and counted. For each pair: RMS and max |A − B|, the normalised RMS (RMS / scale, where
/// scale = the larger peak-to-peak range of A and B over the compared samples, at least the
/// signal's absolute floor), and the first time |A − B| leaves its tolerance band
///
///   band(t) = max(floor(signal), k·E_A(t), k·E_B(t)),
///
/// E_X(t) = the running maximum up to t of |run_X(h) − run_X(h/2)|: engine X's own
/// step-size error (Erez, Tassa & Todorov, ICRA 2015). k = 4 by default: for a first-order
/// integrator the error of run(h) is ≈ 2·|run(h) − run(h/2)| (Richardson), and the two
/// engines' errors can add (another factor 2). A source without a self-check (the robot, a
/// reference) contributes nothing but the floor. Verdict per signal: "agree" if |A − B|
/// never leaves the band, else "disagree" from the first exit on.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zmpctl/host/log_table.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl::compare {

/// One signal in time: t strictly increasing; values may be NaN.
struct Series {
  std::vector<double> t_s;
  std::vector<double> value;
};

/// Column @p signal of @p log against its "t" column (empty if the log has no such column).
Series series(const LogTable& log, const std::string& signal);

/// Linear interpolation at @p t_s; a stamp within 1e-9 s of a sample gives that sample
/// exactly. NaN outside [t_front, t_back] or when a bracketing sample is NaN.
double interpolate(const Series& s, double t_s);

/// A − B on common time stamps.
struct Difference {
  std::vector<double> t_s;      ///< the sparser source's stamps within the overlap
  std::vector<double> a, b;     ///< values at t_s (NaN where missing)
  std::vector<double> diff;     ///< a − b; NaN where a or b is NaN (skipped)
  std::size_t skipped_nan = 0;  ///< stamps skipped because a or b was NaN
  bool interpolated = false;    ///< some stamps were not on the other source's grid
  double t_begin_s = NAN;       ///< overlap of the two sources
  double t_end_s = NAN;
};
Difference difference(const Series& a, const Series& b);

struct Stats {
  std::size_t compared = 0;  ///< samples with both values finite
  std::size_t skipped_nan = 0;
  double rms = NAN;      ///< sqrt(mean((A − B)²)) over the compared samples
  double max_abs = NAN;  ///< max |A − B|
  double t_max_s = NAN;  ///< where the max is (first occurrence)
  double scale = NAN;    ///< max(ptp(A), ptp(B), floor) over the compared samples
  double nrms = NAN;     ///< rms / scale
};
Stats statistics(const Difference& d, double floor);

/// Running maximum of |diff| of a self-consistency difference, as a step function of time
/// (0 before the first sample; the overall maximum after the last).
class Envelope {
 public:
  Envelope() = default;
  explicit Envelope(const Difference& self);
  double at(double t_s) const;
  double max() const noexcept { return running_.empty() ? 0.0 : running_.back(); }
  bool empty() const noexcept { return t_s_.empty(); }

 private:
  std::vector<double> t_s_, running_;
};

struct Band {
  double floor = 0.0;
  double factor = 4.0;
  std::vector<const Envelope*> self;  ///< the engines' own step-size errors (none for a reference)
  double at(double t_s) const;
};

struct BandCheck {
  double first_exit_t_s = NAN;  ///< first stamp where |A − B| > band(t); NaN if never
  std::size_t outside = 0;      ///< compared samples outside the band
  double band_at_end = NAN;     ///< band at the last compared stamp
  bool agree() const noexcept { return outside == 0; }
};
BandCheck check_band(const Difference& d, const Band& band);

/// Absolute floor of the tolerance band per signal kind (SI): cop, com_x 1e-4 m; phi, q.*
/// 1e-4 rad; tau.* 1e-3 N·m; f.* 0.05 N. Also the smallest normalising scale.
double signal_floor(const std::string& signal);
/// "m", "rad", "N·m", "N".
std::string signal_unit(const std::string& signal);
/// The compared signals of a robot's logs, in log order: cop, phi, com_x, q.*, tau.*, f.*.
std::vector<std::string> compared_signals(const RobotModel& robot);
/// The same, from a log's header (the columns present).
std::vector<std::string> compared_signals(const LogTable& log);

// ----------------------------------------------------------------------------------- events

struct Event {
  double t_s = 0.0;
  std::string name;
};
/// Entries of summary.json "phases" ([{phase, t_s}]).
std::vector<Event> phase_events(const nlohmann::json& summary);
/// The support column's value at the first row and at every change.
std::vector<Event> support_events(const LogTable& log);

/// One switch of every source side by side.
struct EventRow {
  std::vector<std::optional<Event>> cells;  ///< one per source; empty where that source has no such event
  bool same = true;                         ///< every source has this event
  double spread_s = 0.0;                    ///< max t − min t over the sources that have it
};
/// Rows of events aligned by name, not by position: source by source, the alignment that pairs
/// the most events of equal name in order (a longest common subsequence), among those the one
/// with the smallest time differences; an event no other source has (an extra brief support, a
/// fall) gets a row of its own, in time order, instead of shifting every later row.
std::vector<EventRow> align_events(const std::vector<std::vector<Event>>& per_source);

// ------------------------------------------------------------------------------------ model

struct ModelDifference {
  std::string quantity;  ///< e.g. "links[body].mass_kg", "contact_points[toe].position_m.x"
  double a = NAN, b = NAN;
  double diff = NAN;  ///< b − a (NaN if the quantity is missing on one side)
  std::string note;   ///< e.g. "missing in B"
};
/// Differences beyond @p tolerance (absolute, SI) between two summary.json backend.model
/// objects: total mass, CoM, each link's mass, inertia and CoM, each contact point's position;
/// links or contact points present on one side only.
std::vector<ModelDifference> compare_models(const nlohmann::json& a, const nlohmann::json& b, double tolerance);
/// A Markdown table: quantity | A | B | difference.
std::string model_difference_table(const std::string& name_a, const std::string& name_b,
                                   const std::vector<ModelDifference>& diffs);

// -------------------------------------------------------------------------------- reference

struct ReferenceColumn {
  std::string column;  ///< in the reference file
  std::string signal;  ///< log signal it is compared with; "" = ignored
  std::string why;     ///< how the mapping was decided
};

/// Map the columns of an external reference to log signals. In order of precedence:
/// 1. @p explicit_map "COL=SIGNAL,COL=-,…" (- ignores a column);
/// 2. a column named like a log signal (cop, phi, q.right_ankle, …) is that signal;
/// 3. docs/model.md's names for the 5-link model: P → cop, phi → phi, thRA/thRH/thLH/thLA →
///    q.<right ankle, right hip, left hip, left ankle>, tauRA… → tau.<same>, FRO/FRI/FLI/FLO
///    → f.<right outer, right inner, left inner, left outer>, joints and cells found from the
///    robot's feet (ankle = the foot's joint, hip = the leg's other joint); tauf (the
///    integrator state of eq. (26)) is not logged and is ignored.
/// "t" is required. Throws ConfigError naming @p file and the column, with a fix, for an
/// unknown column, a map entry naming a column or signal that does not exist, or no t.
std::vector<ReferenceColumn> map_reference(const std::vector<std::string>& header, const std::string& explicit_map,
                                           const RobotModel& robot, const std::string& file);

struct Reference {
  std::string file;
  LogTable table;
  std::vector<ReferenceColumn> columns;
  /// The reference's series for a log signal (empty if no column maps to it).
  Series series_for(const std::string& signal) const;
};

// ---------------------------------------------------------------------------------- analysis

/// What `compare` knows about one backend after its runs.
struct RunData {
  std::string backend;
  std::filesystem::path dir;         ///< DIR/<backend>
  std::optional<LogTable> log;       ///< absent: the run produced no log
  nlohmann::json summary;            ///< summary.json (null if absent)
  std::string failure;               ///< why there is no log (names run.log)
  bool realtime = false;             ///< the robot: no self-check
  std::filesystem::path half_dir;    ///< DIR/<backend>@half ("" if none)
  std::optional<LogTable> half_log;  ///< the run at half the physics step
  nlohmann::json half_summary;
  std::string half_failure;
};

struct Options {
  double band_factor = 4.0;          ///< k of the band rule
  std::optional<double> fail_above;  ///< --fail-above X on the normalised RMS
};

struct PairResult {
  std::string a, b;  ///< source names (backend or "reference")
  std::string signal;
  Stats stats;
  BandCheck band;
  double t_begin_s = NAN, t_end_s = NAN;
  bool interpolated = false;
  /// A − B and band(t) on the compared stamps (for the difference figures; not in comparison.json).
  std::vector<double> t_s, diff, band_value;
};

/// Triangulation of one signal over three or more engines: with each pair's verdict (band rule
/// above), the engine that disagrees with every other while those agree among themselves is the
/// outlier; when every pair disagrees, all differ.
struct Triangulation {
  std::string signal;
  std::vector<std::string> engines;  ///< the engines compared on this signal
  std::string verdict;               ///< "agree", "outlier", "all differ", "inconclusive"
  std::string outlier;               ///< the outlier engine ("" unless verdict == "outlier")
  double from_t_s = NAN;             ///< first time a pair of the verdict left its band (NaN for "agree")
  std::string detail;                ///< one sentence: which pairs left their bands when
};
/// @p pairs: every pair result (other signals and the reference are ignored). Returns nothing
/// (verdict "") when fewer than three of @p engines were compared on @p signal.
Triangulation triangulate(const std::string& signal, const std::vector<std::string>& engines,
                          const std::vector<PairResult>& pairs);

struct SelfResult {
  std::string backend;
  std::string signal;
  Stats stats;
  double t_end_s = NAN;  ///< end of the time both step sizes covered
};

struct Comparison {
  std::vector<std::string> signals;
  std::vector<std::string> sources;           ///< backends (in --backends order) then "reference" if given
  std::vector<PairResult> pairs;              ///< per signal, per pair of sources that both have it
  std::vector<Triangulation> triangulations;  ///< per signal, when three or more engines have a log
  std::vector<SelfResult> self;               ///< per backend with a self-check, per signal
  std::vector<std::string> phase_sources;     ///< runs with a log (backends and <backend>@half), for phases/supports
  std::vector<EventRow> phases, supports;
  double band_factor = 4.0;
  std::optional<double> fail_above;
  std::vector<std::string> above;  ///< "a vs b: signal (nrms …)" exceeding fail_above
  std::vector<std::string> notes;  ///< e.g. a backend without self-check
};

Comparison analyse(const std::vector<RunData>& runs, const Reference* reference, const Options& options);

/// A figure of the report: title and path relative to the report.
struct Figure {
  std::string title;
  std::string path;
};
struct ReportContext {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string reference_file;
  std::size_t jobs = 1;  ///< child processes at a time (wall times include contention)
  std::vector<Figure> figures;
  std::string figures_note;  ///< e.g. "gnuplot not found: no figures"
};

nlohmann::json to_json(const Comparison& c, const std::vector<RunData>& runs, const ReportContext& ctx);
std::string report_markdown(const Comparison& c, const std::vector<RunData>& runs, const ReportContext& ctx);

}  // namespace zmpctl::compare
