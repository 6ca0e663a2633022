// zmpctl view: one self-contained HTML page (uPlot and the viewer inlined, the data embedded) of
// one or more run directories overlaid, or of one comparison directory (core/view).
#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "zmpctl/host/runner.hpp"
#include "zmpctl/view/view.hpp"

namespace zmpctl::app {

namespace fs = std::filesystem;

int cmd_view(const ViewOptions& o) {
  if (!view::have_charting()) {
    std::cerr << "error: this zmpctl was built without uPlot (core/view/web/node_modules was missing when cmake ran); "
                 "run scripts/install-deps.sh (npm ci in core/view/web), re-run cmake and build again\n";
    return kExitBadInput;
  }
  std::vector<fs::path> dirs(o.dirs.begin(), o.dirs.end());
  fs::path out;
  try {
    const nlohmann::json data = view::page_data(dirs, view::Limits{});
    if (!o.out.empty()) {
      out = o.out;
    } else if (dirs.size() == 1) {
      out = dirs.front() / "view.html";
    } else {
      std::cerr << "error: --out: needed with more than one directory (the page belongs to none of them); "
                   "e.g. --out out/view.html\n";
      return kExitBadInput;
    }
    view::write_page(out, view::render_html(data), "--out");
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
  std::cout << "zmpctl view: wrote " << out.string() << '\n';
  if (o.open) {
    // xdg-open detaches; the page needs no server (file://).
    const std::string cmd = "xdg-open '" + fs::absolute(out).string() + "' >/dev/null 2>&1 &";
    if (out.string().find('\'') != std::string::npos || std::system(cmd.c_str()) != 0)
      std::cerr << "zmpctl view: could not start a browser (xdg-open); open " << out.string() << " yourself\n";
  }
  return kExitOk;
}

}  // namespace zmpctl::app
