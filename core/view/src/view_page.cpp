// The self-contained HTML page (view.hpp): uPlot and the viewer's own JS/CSS inlined (embedded
// into the binary at build time, view_assets.cpp), the data as JSON in a non-executed script.
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "zmpctl/error.hpp"
#include "zmpctl/view/view.hpp"

namespace zmpctl::view {

namespace assets {
extern const unsigned char uplot_js[], uplot_css[], viewer_js[], viewer_css[], sweep_js[], axes_js[];
extern const std::size_t uplot_js_size, uplot_css_size, viewer_js_size, viewer_css_size, sweep_js_size, axes_js_size;
}  // namespace assets

namespace {

std::string asset(const unsigned char* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Text safe inside <script>…</script> and <style>: no "</script" (any case) or "<!--" can end or
/// change the element ("<\/" and "<\!" mean the same inside a JS string or regular expression).
std::string script_safe(const std::string& js) {
  std::string out;
  out.reserve(js.size());
  for (std::size_t i = 0; i < js.size(); ++i) {
    if (js[i] == '<' && i + 1 < js.size()) {
      std::string next = js.substr(i + 1, 7);
      for (char& c : next) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (next == "/script" || next.rfind("/style", 0) == 0 || next.rfind("!--", 0) == 0) {
        out += "<\\";
        continue;
      }
    }
    out += js[i];
  }
  return out;
}

/// JSON with <, > and & written as \u escapes: valid JSON, and inert inside any HTML element.
std::string json_safe(const nlohmann::json& data) {
  const std::string s = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(s.size() + s.size() / 50);
  for (const char ch : s) {
    if (ch == '<') out += "\\u003c";
    else if (ch == '>') out += "\\u003e";
    else if (ch == '&') out += "\\u0026";
    else out += ch;
  }
  return out;
}

std::string html_text(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

// Installed before anything else runs: every uncaught error and console.error is kept in the
// page (#zmpctl-errors, and the count in <html data-errors>), where a test or a user sees it.
const char* kErrorCapture = R"JS(
(function () {
  var root = document.documentElement;
  root.setAttribute('data-errors', '0');
  function keep(msg) {
    var box = document.getElementById('zmpctl-errors');
    root.setAttribute('data-errors', String(Number(root.getAttribute('data-errors')) + 1));
    if (box) { box.hidden = false; box.appendChild(document.createTextNode(String(msg) + '\n')); }
  }
  window.addEventListener('error', function (e) { keep('error: ' + (e.message || e.type) + (e.filename ? ' (' + e.filename + ':' + e.lineno + ')' : '')); });
  window.addEventListener('unhandledrejection', function (e) { keep('unhandled rejection: ' + e.reason); });
  var orig = console.error;
  console.error = function () { keep('console.error: ' + Array.prototype.join.call(arguments, ' ')); return orig.apply(console, arguments); };
})();
)JS";

}  // namespace

bool have_charting() { return ZMPCTL_VIEW_HAVE_UPLOT != 0; }

std::string render_html(const nlohmann::json& data) {
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\" data-ready=\"0\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"generator\" content=\"" + html_text(data.value("generator", "zmpctl")) + "\">\n";
  h += "<title>" + html_text(data.value("title", "")) + " — zmpctl view</title>\n";
  h += "<style>\n" + script_safe(asset(assets::uplot_css, assets::uplot_css_size)) + "\n</style>\n";
  h += "<style>\n" + script_safe(asset(assets::viewer_css, assets::viewer_css_size)) + "\n</style>\n";
  h += "</head>\n<body>\n<pre id=\"zmpctl-errors\" hidden></pre>\n<div id=\"app\"></div>\n";
  h += "<script>" + std::string(kErrorCapture) + "</script>\n";
  h += "<script type=\"application/json\" id=\"zmpctl-data\">" + json_safe(data) + "</script>\n";
  h += "<script>\n" + script_safe(asset(assets::uplot_js, assets::uplot_js_size)) + "\n</script>\n";
  h += "<script>\n" + script_safe(asset(assets::axes_js, assets::axes_js_size)) + "\n</script>\n";
  h += "<script>\n" + script_safe(asset(assets::sweep_js, assets::sweep_js_size)) + "\n</script>\n";
  h += "<script>\n" + script_safe(asset(assets::viewer_js, assets::viewer_js_size)) + "\n</script>\n";
  h += "</body>\n</html>\n";
  return h;
}

void write_page(const std::filesystem::path& file, const std::string& html, const std::string& option) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw ConfigError(ConfigIssue{file.string(), "", option + " names a directory", "a file name, e.g. view.html",
                                  "a directory", "add a file name"});
  std::ofstream out(file, std::ios::binary);
  if (out) out << html;
  if (out) out.close();
  if (!out)
    throw ConfigError(ConfigIssue{file.string(), "", "cannot write the page", "a writable file", std::strerror(errno),
                                  "check that its directory exists and is writable, or give another " + option});
}

}  // namespace zmpctl::view
