// Reading a sweep spec (sweep/spec.hpp) with the scenario reader's strictness (core/src/json_reader.hpp).
#include "zmpctl/sweep/spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "json_reader.hpp"
#include "json_text.hpp"

namespace zmpctl::sweep {

using detail::describe_json;
using detail::JsonReader;
using detail::Range;
namespace fs = std::filesystem;

double Distribution::mean() const {
  switch (kind) {
    case Kind::uniform:
      return 0.5 * (a + b);
    case Kind::normal:
      return a;
    case Kind::log_uniform:
      return (b - a) / std::log(b / a);
  }
  return 0.0;
}

double Distribution::variance() const {
  switch (kind) {
    case Kind::uniform:
      return (b - a) * (b - a) / 12.0;
    case Kind::normal:
      return b * b;
    case Kind::log_uniform: {
      const double l = std::log(b / a);
      const double m = (b - a) / l;
      return (b * b - a * a) / (2.0 * l) - m * m;
    }
  }
  return 0.0;
}

std::size_t Spec::points() const {
  std::size_t n = 1;
  for (const auto& a : grid) n *= a.values.size();
  return n * std::max<std::size_t>(1, samples);
}

namespace {

constexpr const char* kKeyHint = "a dot-separated --set key of the scenario, e.g. environment.slope_rad";

bool valid_key(const std::string& k) {
  if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos) return false;
  return k.find('=') == std::string::npos;
}

bool valid_backend(const std::string& b) {
  return !b.empty() && std::all_of(b.begin(), b.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

/// The grid's keys in the order the spec file writes them (nlohmann::json's objects are sorted).
std::vector<std::string> grid_key_order(const std::string& text) {
  std::vector<std::string> keys;
  const auto doc = nlohmann::ordered_json::parse(text);  // parse_strict has accepted the text
  if (doc.is_object() && doc.contains("grid") && doc["grid"].is_object())
    for (const auto& [key, value] : doc["grid"].items()) keys.push_back(key);
  return keys;
}

void read_grid(JsonReader& root, Spec& s, IssueList& issues, const std::vector<std::string>& order) {
  const auto* g = root.raw("grid");
  if (!g) return;
  const std::string gp = root.pointer_of("grid");
  if (!g->is_object()) {
    issues.add({s.file, gp, "wrong type",
                "an object of axes: {\"KEY\": [values] or {\"from\": a, \"to\": b, \"n\": k}}", describe_json(*g), ""});
    return;
  }
  if (g->empty()) issues.add({s.file, gp, "empty grid", "at least one axis", "{}", "remove \"grid\" or add an axis"});
  for (auto it = g->begin(); it != g->end(); ++it) {
    GridAxis axis;
    axis.key = it.key();
    axis.pointer = gp + "/" + detail::pointer_token(it.key());
    if (!valid_key(axis.key)) {
      issues.add({s.file, axis.pointer, "malformed key", kKeyHint, "\"" + axis.key + "\"", ""});
      continue;
    }
    if (it->is_array()) {
      if (it->empty()) {
        issues.add({s.file, axis.pointer, "empty axis", "a non-empty list of values", "[]", "give at least one value"});
        continue;
      }
      for (const auto& v : *it) axis.values.push_back(v);
    } else if (it->is_object()) {
      const std::size_t before = issues.issues().size();
      JsonReader r(*it, s.file, axis.pointer, issues);
      const double from = r.number("from", std::nullopt);
      const double to = r.number("to", std::nullopt);
      const double n = r.number("n", std::nullopt, Range::between(1.0, 1e6), "number of values, endpoints included");
      if (r.has("n") && n != std::floor(n))
        r.error("n", "not an integer", "a positive integer", describe_json(it->at("n")));
      r.finish();
      if (issues.issues().size() != before) continue;
      const auto k = static_cast<std::size_t>(n);
      for (std::size_t i = 0; i < k; ++i)
        axis.values.emplace_back(k == 1 ? from
                                 : i + 1 == k
                                     ? to
                                     : from + (to - from) * static_cast<double>(i) / static_cast<double>(k - 1));
    } else {
      issues.add({s.file, axis.pointer, "wrong type", "a list of values, or {\"from\": a, \"to\": b, \"n\": k}",
                  describe_json(*it), ""});
      continue;
    }
    s.grid.push_back(std::move(axis));
  }
  // Axes in the spec's order: the first is the outermost loop and results.csv's first value column.
  auto rank = [&](const GridAxis& a) {
    return static_cast<std::size_t>(std::find(order.begin(), order.end(), a.key) - order.begin());
  };
  std::stable_sort(s.grid.begin(), s.grid.end(),
                   [&](const GridAxis& a, const GridAxis& b) { return rank(a) < rank(b); });
}

void read_distribution(const nlohmann::json& j, const std::string& pointer, Spec& s, IssueList& issues) {
  RandomParam p;
  p.pointer = pointer;
  JsonReader r(j, s.file, pointer, issues);
  if (!r.ok()) return;
  const std::size_t before = issues.issues().size();
  const char* forms = "one of \"uniform\": [low, high], \"normal\": [mean, sd], \"log_uniform\": [low, high]";
  std::vector<std::string> kinds;
  for (const char* k : {"uniform", "normal", "log_uniform"})
    if (r.has(k)) kinds.emplace_back(k);
  p.scale = r.boolean("scale", false);
  p.offset = r.boolean("offset", false);
  if (p.scale && p.offset)
    r.error("offset", "\"scale\" and \"offset\" together",
            "one of them: a draw multiplies or is added to the scenario's value", "both true");
  if (kinds.size() != 1) {
    for (const char* k : {"uniform", "normal", "log_uniform"}) r.allow(k);
    r.finish();
    if (issues.issues().size() == before)
      r.error("", kinds.empty() ? "missing the distribution" : "a parameter has one distribution", forms,
              describe_json(j));
    return;
  }
  const std::string& kind = kinds.front();
  const auto* v = r.raw(kind);
  r.finish();
  if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number()) {
    issues.add({s.file, r.pointer_of(kind), "wrong type", "two numbers, e.g. [0.9, 1.1]", describe_json(*v), ""});
    return;
  }
  p.dist.a = (*v)[0].get<double>();
  p.dist.b = (*v)[1].get<double>();
  if (!std::isfinite(p.dist.a) || !std::isfinite(p.dist.b)) {
    issues.add({s.file, r.pointer_of(kind), "not finite", "finite numbers", describe_json(*v), ""});
    return;
  }
  if (kind == "normal") {
    p.dist.kind = Distribution::Kind::normal;
    if (p.dist.b < 0.0)
      issues.add(
          {s.file, r.pointer_of(kind) + "/1", "out of range", "a standard deviation ≥ 0", describe_json((*v)[1]), ""});
  } else {
    p.dist.kind = kind == "uniform" ? Distribution::Kind::uniform : Distribution::Kind::log_uniform;
    if (!(p.dist.a <= p.dist.b))
      issues.add({s.file, r.pointer_of(kind), "out of range", "low ≤ high", describe_json(*v), "write [low, high]"});
    else if (kind == "log_uniform" && !(p.dist.a > 0.0))
      issues.add({s.file, r.pointer_of(kind) + "/0", "out of range", "low > 0 (a log-uniform draw is positive)",
                  describe_json((*v)[0]), ""});
  }
  if (issues.issues().size() == before) s.random.push_back(p);
}

void read_random(JsonReader& root, Spec& s, IssueList& issues) {
  auto r = root.object("random", false);
  if (!r) return;
  const double n = r->number("samples", std::nullopt, Range::between(1.0, 1e7), "random samples per grid point");
  if (r->has("samples") && n != std::floor(n))
    r->error("samples", "not an integer", "a positive integer", describe_json(s.given["random"]["samples"]));
  s.samples = static_cast<std::size_t>(n);
  const auto* params = r->raw("params");
  if (!params) {
    r->error("params", "missing required key", "an object {\"KEY\": {\"uniform\": [a, b]}, ...}", "nothing", "");
  } else if (!params->is_object() || params->empty()) {
    r->error("params", params->is_object() ? "no random parameter" : "wrong type",
             "an object {\"KEY\": {\"uniform\": [a, b]}, ...}", describe_json(*params), "");
  } else {
    for (auto it = params->begin(); it != params->end(); ++it) {
      const std::string ptr = r->pointer_of("params") + "/" + detail::pointer_token(it.key());
      if (!valid_key(it.key())) {
        issues.add({s.file, ptr, "malformed key", kKeyHint, "\"" + it.key() + "\"", ""});
        continue;
      }
      const std::size_t before = s.random.size();
      read_distribution(*it, ptr, s, issues);
      if (s.random.size() > before) s.random.back().key = it.key();
    }
  }
  r->finish();
}

void read_metrics(JsonReader& root, Spec& s, IssueList& issues) {
  const auto* m = root.raw("metrics");
  if (!m) return;
  if (!m->is_array()) {
    issues.add({s.file, "/metrics", "wrong type", "a list of {\"name\", \"signal\", \"stat\", \"phase\"}",
                describe_json(*m), ""});
    return;
  }
  for (std::size_t i = 0; i < m->size(); ++i) {
    MetricSpec ms;
    ms.pointer = "/metrics/" + std::to_string(i);
    JsonReader r((*m)[i], s.file, ms.pointer, issues);
    if (!r.ok()) continue;
    ms.name = r.string("name", std::nullopt);
    ms.signal = r.string("signal", std::nullopt);
    ms.stat = r.string("stat", std::nullopt, {"min", "max", "mean", "max_abs", "final"});
    ms.phase = r.string("phase", "");
    r.allow("description");
    r.finish();
    for (const auto& other : s.metrics)
      if (other.name == ms.name)
        issues.add({s.file, ms.pointer + "/name", "metric named twice", "a unique name", "\"" + ms.name + "\"", ""});
    s.metrics.push_back(ms);
  }
}

}  // namespace

Spec load_spec(const std::string& path, const std::vector<std::string>& cli_set) {
  Spec s;
  s.file = path;
  const std::string text = detail::read_config_file(path);
  s.given = detail::parse_strict(text, path);
  IssueList issues;
  JsonReader root(s.given, path, "", issues);
  if (!root.ok()) issues.throw_if_any();
  s.description = root.string("description", "");
  const std::string scenario = root.string("scenario", std::nullopt);
  if (!scenario.empty()) {
    fs::path p = scenario;
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    s.scenario = p.lexically_normal().string();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      root.error("scenario", "no such scenario file", "a path to a scenario, relative to the spec file",
                 "\"" + scenario + "\" (" + s.scenario + ")", "e.g. \"../scenarios/balance.json\"");
  }
  s.backends = root.string_list("backends", std::nullopt);
  if (root.has("backends") && s.backends.empty() && s.given["backends"].is_array())
    root.error("backends", "no backend", "a non-empty list, e.g. [\"ode\", \"simbody\"]", "[]");
  for (std::size_t i = 0; i < s.backends.size(); ++i) {
    if (!valid_backend(s.backends[i]))
      issues.add({path, "/backends/" + std::to_string(i), "invalid backend name",
                  "letters, digits, '_' or '-' (a plugin name)", "\"" + s.backends[i] + "\"",
                  "`zmpctl plugins` lists the backends"});
    for (std::size_t j = 0; j < i; ++j)
      if (s.backends[j] == s.backends[i])
        issues.add({path, "/backends/" + std::to_string(i), "backend named twice", "each backend once",
                    "\"" + s.backends[i] + "\"", ""});
  }
  if (const auto* set = root.raw("set")) {
    if (!set->is_object()) {
      issues.add({path, "/set", "wrong type", "an object {\"KEY\": value} of overrides for every run",
                  describe_json(*set), ""});
    } else {
      for (auto it = set->begin(); it != set->end(); ++it) {
        if (!valid_key(it.key()))
          issues.add(
              {path, "/set/" + detail::pointer_token(it.key()), "malformed key", kKeyHint, "\"" + it.key() + "\"", ""});
        else s.set.push_back(it.key() + "=" + it->dump());
      }
    }
  }
  s.set.insert(s.set.end(), cli_set.begin(), cli_set.end());
  read_grid(root, s, issues, grid_key_order(text));
  read_random(root, s, issues);
  const double seed = root.number("seed", 1.0, Range::between(0.0, 9007199254740992.0), "a non-negative integer");
  if (root.has("seed") && seed != std::floor(seed))
    root.error("seed", "not an integer", "a non-negative integer", describe_json(s.given["seed"]));
  s.seed = static_cast<std::uint64_t>(seed);
  read_metrics(root, s, issues);
  if (auto lim = root.object("limits", false)) {
    s.wall_time_s =
        lim->number("wall_time_s", 600.0, Range::positive(), "seconds of wall time per run before it is killed");
    lim->finish();
  }
  root.finish();
  issues.throw_if_any();
  return s;
}

}  // namespace zmpctl::sweep
