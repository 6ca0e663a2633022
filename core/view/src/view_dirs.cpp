// Which kind of directory was given, and the page data of one or more of them (view.hpp).
#include "view_io.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/version.hpp"
#include "zmpctl/view/view.hpp"

namespace zmpctl::view {

namespace {
namespace fs = std::filesystem;
const char* kWhat =
    "the output directory of `zmpctl run` (log.csv, config.resolved.json), of `zmpctl compare` (comparison.json) or "
    "of `zmpctl sweep` (sweep.json, results.csv)";
}  // namespace

DirKind classify(const fs::path& dir) {
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (!fs::exists(st))
    throw ConfigError(
        ConfigIssue{dir.string(), "", "no such directory", kWhat, "nothing at this path", "check the path"});
  if (!fs::is_directory(st))
    throw ConfigError(
        ConfigIssue{dir.string(), "", "not a directory", kWhat, "a file", "give the directory that holds it"});
  if (fs::is_regular_file(dir / "comparison.json", ec)) return DirKind::compare;
  if (fs::is_regular_file(dir / "sweep.json", ec) && fs::is_regular_file(dir / "results.csv", ec))
    return DirKind::sweep;
  if (fs::is_regular_file(dir / "log.csv", ec)) return DirKind::run;
  throw ConfigError(ConfigIssue{dir.string(), "", "neither a run nor a comparison directory, nor a sweep directory",
                                kWhat, "no log.csv, no comparison.json, no sweep.json with results.csv",
                                "give the --out directory of zmpctl run or zmpctl compare, or of zmpctl sweep"});
}

nlohmann::json page_data(const std::vector<fs::path>& dirs, const Limits& limits) {
  if (dirs.empty())
    throw ConfigError(
        ConfigIssue{"<command line>", "", "no directory given", kWhat, "none", "e.g. zmpctl view out/stepping_flat"});
  std::vector<DirKind> kinds;
  for (const auto& d : dirs) kinds.push_back(classify(d));
  nlohmann::json page;
  page["generator"] = std::string("zmpctl ") + kSdkVersion;
  if (kinds.front() == DirKind::compare) {
    if (dirs.size() > 1)
      throw ConfigError(ConfigIssue{dirs[1].string(), "", "a comparison is shown alone",
                                    "one comparison directory, or run directories only",
                                    std::to_string(dirs.size()) + " directories", "write one page per comparison"});
    page["kind"] = "compare";
    page["compare"] = compare_page_data(dirs.front(), limits);
    page["runs"] = page["compare"]["runs"];
    page["compare"].erase("runs");
    // compare_page_data's scenario is already a shown path (view_io.hpp); without one, the folder's.
    const std::string scenario = page["compare"].value("scenario", "");
    page["title"] = "comparison: " + (scenario.empty() ? shown_path(dirs.front().string()) : scenario);
    return page;
  }
  if (kinds.front() == DirKind::sweep) {
    if (dirs.size() > 1)
      throw ConfigError(ConfigIssue{dirs[1].string(), "", "a sweep is shown alone",
                                    "one sweep directory, or run directories only",
                                    std::to_string(dirs.size()) + " directories", "write one page per sweep"});
    page["kind"] = "sweep";
    page["sweep"] = sweep_page_data(dirs.front(), limits);
    page["runs"] = nlohmann::json::array();
    const std::string spec = page["sweep"].value("spec_file", "");
    page["title"] = "sweep: " + (spec.empty() ? shown_path(dirs.front().string()) : spec);
    return page;
  }
  page["kind"] = "runs";
  page["runs"] = nlohmann::json::array();
  std::string title;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    if (kinds[i] != DirKind::run)
      throw ConfigError(ConfigIssue{
          dirs[i].string(), "", kinds[i] == DirKind::sweep ? "a sweep is shown alone" : "a comparison is shown alone",
          "run directories only, or one comparison directory", "a comparison among runs",
          "write one page for the comparison and one for the runs"});
    const fs::path d = dirs[i].filename().empty() ? dirs[i].parent_path() : dirs[i];
    page["runs"].push_back(run_data(dirs[i], d.filename().string(), limits));
    title += (title.empty() ? "" : ", ") + d.filename().string();
  }
  page["title"] = title;
  return page;
}

}  // namespace zmpctl::view
