#include "browser.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace zmpctl::test::browser {

namespace fs = std::filesystem;

namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// The flags of a robust, quiet headless run as root: a fresh profile each time, no network
/// services, no GPU.
std::string command(const std::string& what, const fs::path& page, const std::string& fragment) {
  const fs::path profile = temp_dir("chromium-profile");
  return chromium() +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync "
         "--disable-extensions --allow-file-access-from-files --virtual-time-budget=15000 "
         "--user-data-dir=" +
         quote(profile.string()) + " " + what + " " + quote("file://" + fs::absolute(page).string() + fragment);
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string decode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const std::size_t semi = s.find(';', i);
    const std::string ent = semi == std::string::npos ? "" : s.substr(i + 1, semi - i - 1);
    if (ent == "lt") out += '<';
    else if (ent == "gt") out += '>';
    else if (ent == "amp") out += '&';
    else if (ent == "quot") out += '"';
    else if (ent == "#39") out += '\'';
    else if (ent == "nbsp") out += "\xC2\xA0";
    else {
      out += s[i];
      continue;
    }
    i = semi;
  }
  return out;
}

}  // namespace

std::string chromium() {
  const char* c = std::getenv("ZMPCTL_CHROMIUM");
  return c && *c ? c : "/usr/bin/chromium";
}

std::string dump_dom(const fs::path& page, const std::string& fragment, const fs::path& log) {
  const fs::path out = log.parent_path() / (log.stem().string() + ".dom.html");
  const std::string cmd =
      "{ " + command("--dump-dom", page, fragment) + " > " + quote(out.string()) + " 2> " + quote(log.string()) + "; }";
  std::string output;
  const int rc = run_command(cmd, &output);
  const std::string dom = read_all(out);
  if (rc != 0 || dom.empty())
    throw std::runtime_error("chromium --dump-dom failed (exit " + std::to_string(rc) + "); see " + log.string());
  return dom;
}

void screenshot(const fs::path& page, const std::string& fragment, const fs::path& png, int width, int height) {
  fs::remove(png);
  const std::string cmd = "{ " +
                          command("--hide-scrollbars --window-size=" + std::to_string(width) + "," +
                                      std::to_string(height) + " --screenshot=" + quote(png.string()),
                                  page, fragment) +
                          " > /dev/null 2>&1; }";
  std::string output;
  const int rc = run_command(cmd, &output);
  if (rc != 0 || !fs::exists(png))
    throw std::runtime_error("chromium --screenshot failed (exit " + std::to_string(rc) + ")");
}

int run_in(const fs::path& cwd, const std::vector<std::string>& argv, std::string* output) {
  std::string cmd = "cd " + quote(cwd.string()) + " &&";
  for (const auto& a : argv) cmd += " " + quote(a);
  return run_command(cmd, output);
}

std::vector<std::string> y_tick_labels(const Element& chart) {
  const nlohmann::json ticks = nlohmann::json::parse(chart.at("data-y-ticks"));
  if (!ticks.is_array()) throw std::runtime_error("data-y-ticks is not an array: " + chart.at("data-y-ticks"));
  std::vector<std::string> out;
  for (const auto& t : ticks) out.push_back(t.get<std::string>());
  return out;
}

const std::string& Element::at(const std::string& a) const {
  const auto it = attr.find(a);
  if (it == attr.end()) throw std::runtime_error("<" + tag + "> has no attribute " + a);
  return it->second;
}

double Element::num(const std::string& a) const {
  const std::string& v = at(a);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str()) throw std::runtime_error("<" + tag + "> " + a + "=\"" + v + "\" is not a number");
  return d;
}

std::vector<Element> elements(const std::string& html, const std::string& tag) {
  std::vector<Element> out;
  const std::string open = "<" + tag;
  for (std::size_t p = html.find(open); p != std::string::npos; p = html.find(open, p + 1)) {
    const char after = p + open.size() < html.size() ? html[p + open.size()] : '>';
    if (after != ' ' && after != '>' && after != '/') continue;
    Element e;
    e.tag = tag;
    e.offset = p;
    std::size_t i = p + open.size();
    while (i < html.size() && html[i] != '>') {
      while (i < html.size() && (html[i] == ' ' || html[i] == '/')) ++i;
      std::size_t n0 = i;
      while (i < html.size() && html[i] != '=' && html[i] != ' ' && html[i] != '>') ++i;
      const std::string name = html.substr(n0, i - n0);
      std::string value;
      if (i < html.size() && html[i] == '=') {
        ++i;
        const char q = html[i];
        if (q == '"' || q == '\'') {
          const std::size_t e2 = html.find(q, i + 1);
          value = html.substr(i + 1, e2 - i - 1);
          i = e2 + 1;
        } else {
          const std::size_t v0 = i;
          while (i < html.size() && html[i] != ' ' && html[i] != '>') ++i;
          value = html.substr(v0, i - v0);
        }
      }
      if (!name.empty()) e.attr[name] = decode(value);
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::string element_text(const std::string& html, const std::string& tag, const std::string& id) {
  for (const auto& e : elements(html, tag)) {
    if (!e.has("id") || e.at("id") != id) continue;
    const std::size_t start = html.find('>', e.offset) + 1;
    const std::size_t end = html.find("</" + tag + ">", start);
    return decode(html.substr(start, end - start));
  }
  return "";
}

}  // namespace zmpctl::test::browser
