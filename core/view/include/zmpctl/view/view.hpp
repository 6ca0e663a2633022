#pragma once
/// @file The viewer behind `zmpctl view` and the report.html of compare and sweep: reads run,
/// compare and sweep directories into the page's data (JSON), and writes one self-contained HTML page (uPlot and
/// the project's viewer.js/viewer.css inlined, the data embedded as JSON; no network needed).
///
/// Kinds of directory (classify): a run (log.csv + config.resolved.json, as `zmpctl run` writes),
/// a comparison (comparison.json + <backend>/log.csv, as `zmpctl compare` writes), a sweep
/// (sweep.json + results.csv, as `zmpctl sweep` writes; its page is web/sweep.js). A new kind
/// adds a DirKind, its reader (like compare_page_data) and a page renderer in viewer.js (the
/// `pages` table there) or its own script, and nothing else changes.
///
/// Errors a user can cause (not such a directory, missing log columns, an unreadable file) are
/// ConfigError naming the path, what was expected and the fix; the command line exits 2.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace zmpctl::view {

/// Size limits of the embedded data (docs/view.md, "Limits").
struct Limits {
  /// Rows of one log embedded for the animation and the plots: a longer log is decimated to every
  /// k-th row (k = ceil(rows / max_rows)); phases and supports are taken from every row.
  std::size_t max_rows = 8000;
  /// Points of one difference curve of a comparison (decimated keeping each stride's extreme).
  std::size_t max_diff_points = 2000;
};

enum class DirKind { run, compare, sweep };

/// What @p dir holds; throws ConfigError (naming the path and the fix) when it is neither.
DirKind classify(const std::filesystem::path& dir);

/// The columns a log needs for the viewer, besides the robot's q.* (one per joint).
const std::vector<std::string>& required_columns();

/// One run for the page: label, robot (links, joints, cells, feet from config.resolved.json),
/// slope, phases/supports as intervals, and the (decimated) columns t, cop, cop_ref, phi, com_x,
/// q.*, tau.*, f.*. @p log_dir holds log.csv; @p config is its config.resolved.json (for a compare
/// dir: the backend's folder).
nlohmann::json run_data(const std::filesystem::path& log_dir, const std::string& label, const Limits& limits);

/// A comparison directory: its runs (one per backend with a log), the verdict table of
/// comparison.json, and per pair and signal the difference A − B against time with the tolerance
/// band (recomputed with the compare library from the <backend>@half self-checks, as compare did).
nlohmann::json compare_page_data(const std::filesystem::path& dir, const Limits& limits);

/// A sweep directory: sweep.json's resolved spec, totals and analytic boundary, every row of
/// results.csv (its cells as written), and per row the page of its kept run ("runs/<id>/view.html",
/// relative to the sweep directory; "" when the run was not kept or has no log). A kept run's page
/// is written here when it is missing or older than the run's log.csv.
nlohmann::json sweep_page_data(const std::filesystem::path& dir, const Limits& limits);

/// The page data of one or more directories: several runs overlay in one page; a compare dir is
/// shown alone, and so is a sweep dir (more than one of them, or one mixed with runs, is an error).
nlohmann::json page_data(const std::vector<std::filesystem::path>& dirs, const Limits& limits);

/// The self-contained HTML page for @p data (page_data's result). Every text of the data reaches
/// the page only as JSON inside a <script type="application/json"> (with <, >, & escaped) and is
/// put into the document as text, never as markup.
std::string render_html(const nlohmann::json& data);

/// Whether this build embedded uPlot (false: the build found no core/view/web/node_modules).
bool have_charting();

/// Write @p html to @p file; throws ConfigError naming the file and the fix when it cannot.
void write_page(const std::filesystem::path& file, const std::string& html, const std::string& option);

}  // namespace zmpctl::view
