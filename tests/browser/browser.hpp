#pragma once
// Headless Debian chromium for the viewer's tests: load a page (file://, with a #fragment), let
// its scripts run (virtual time), and read back the DOM it built, or take a screenshot.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace zmpctl::test::browser {

/// /usr/bin/chromium, or $ZMPCTL_CHROMIUM.
std::string chromium();
/// The DOM after the page's scripts ran (chromium --dump-dom). Throws (failing the test) when
/// chromium fails or prints nothing; its stderr goes to @p log.
std::string dump_dom(const std::filesystem::path& page, const std::string& fragment, const std::filesystem::path& log);
/// A PNG of the page at @p width x @p height css px.
void screenshot(const std::filesystem::path& page, const std::string& fragment, const std::filesystem::path& png,
                int width, int height);

/// Run @p argv (argv[0] a path) in the directory @p cwd (through the shell, every word quoted), its
/// stdout and stderr to @p output; returns its exit code. For the paths a page shows, which are
/// relative to where zmpctl ran.
int run_in(const std::filesystem::path& cwd, const std::vector<std::string>& argv, std::string* output);

/// One element of serialized HTML: its tag and attributes (entities decoded), and where it starts.
struct Element {
  std::string tag;
  std::map<std::string, std::string> attr;
  std::size_t offset = 0;
  bool has(const std::string& a) const { return attr.count(a) != 0; }
  const std::string& at(const std::string& a) const;
  double num(const std::string& a) const;
};
/// Every start tag <@p tag ...> in @p html (in document order).
std::vector<Element> elements(const std::string& html, const std::string& tag);
/// The labels uPlot drew on a chart's y axis, as the chart's holder states them (data-y-ticks, a JSON
/// array; web/axes.js). Throws when the attribute is missing or not an array of strings.
std::vector<std::string> y_tick_labels(const Element& chart);
/// The text between <@p tag id="@p id"...> and its end tag, entities decoded ("" if absent).
std::string element_text(const std::string& html, const std::string& tag, const std::string& id);

}  // namespace zmpctl::test::browser
