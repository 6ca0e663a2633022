#include "gnuplot.hpp"

#include <unistd.h>

#include <cstdlib>
#include <system_error>

namespace zmpctl::app {

std::string gnuplot_string(const std::string& text) {
  constexpr std::size_t kPerCall = 32;  // characters per sprintf call
  std::string out, format, codes;
  std::size_t in_call = 0;
  auto flush = [&] {
    if (in_call == 0) return;
    if (!out.empty()) out += ".";
    out += "sprintf(\"" + format + "\"" + codes + ")";
    format.clear();
    codes.clear();
    in_call = 0;
  };
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte == 0) continue;
    format += "%c";
    codes += ", " + std::to_string(byte);
    if (++in_call == kPerCall) flush();
  }
  flush();
  return out.empty() ? "\"\"" : out;
}

std::filesystem::path find_gnuplot() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const auto colon = dirs.find(':', start);
    const std::string dir = dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!dir.empty()) {
      const std::filesystem::path candidate = std::filesystem::path(dir) / "gnuplot";
      std::error_code ec;
      if (std::filesystem::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return {};
}

ChildStatus run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script,
                        const std::filesystem::path& log) {
  const auto status = run_children(gnuplot, {ChildCommand{{script.string()}, log, log}}, 1);
  return status.front();
}

}  // namespace zmpctl::app
