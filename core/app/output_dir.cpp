#include <unistd.h>

#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>
#include <system_error>

#include "commands.hpp"

namespace zmpctl::app {

void write_text(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot write " + path.string() + " (" + ec.message() + ")");
}

bool prepare_output_dir(const std::filesystem::path& dir, const std::string& option) {
  namespace fs = std::filesystem;
  auto fail = [&](const std::string& why, const std::string& hint) {
    std::cerr << "error: " << option << " " << dir.string() << ": " << why << "; " << hint << '\n';
    return false;
  };
  if (dir.empty()) return fail("empty path", "give a directory");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    return fail("exists and is not a directory", "give a new or existing directory, not a file");
  // A path through a file ("file.txt/sub") or without permission fails here, with the reason.
  fs::create_directories(dir, ec);
  if (ec) return fail("cannot create the directory (" + ec.message() + ")", "check the path and its permissions");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) return fail("not writable", "check its permissions");
  return true;
}

RunCompleteness run_completeness(const std::filesystem::path& dir) {
  RunCompleteness c;
  std::error_code ec;
  const auto file = dir / "summary.json";
  if (!std::filesystem::is_regular_file(file, ec)) {
    c.why = "no summary.json: the run was interrupted (killed, or it crashed) before it finished";
    return c;
  }
  try {
    std::ifstream in(file);
    const auto s = nlohmann::json::parse(in);
    if (s.contains("complete") && s["complete"].is_boolean() && !s["complete"].get<bool>()) {
      const double t = s.contains("t_logged_s") && s["t_logged_s"].is_number() ? s["t_logged_s"].get<double>() : -1.0;
      c.why = "interrupted run: summary.json says it did not finish (killed part way" +
              (t >= 0 ? ", log flushed up to t = " + std::to_string(t) + " s" : std::string()) + ")";
      return c;
    }
    c.complete = true;
    if (s.contains("stopped") && s["stopped"].is_boolean() && s["stopped"].get<bool>())
      c.why =
          "stopped by SIGINT/SIGTERM at t = " + (s.contains("t_end_s") ? s["t_end_s"].dump() : std::string("?")) + " s";
  } catch (const std::exception&) {
    c.why = "summary.json is not readable JSON: the run was interrupted while writing it";
  }
  return c;
}

}  // namespace zmpctl::app
