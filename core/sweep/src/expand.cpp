// Grid × random expansion of a sweep (sweep/expand.hpp).
#include "zmpctl/sweep/expand.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "json_reader.hpp"
#include "json_text.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/host/scenario.hpp"

namespace zmpctl::sweep {

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::normal01() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = 0.0;
  while (u1 <= 0.0) u1 = uniform01();  // log(0) excluded
  const double u2 = uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * std::numbers::pi * u2);
}

Rng point_rng(std::uint64_t seed, std::uint64_t index) {
  Rng mix(seed);
  const std::uint64_t a = mix.next();
  Rng mix2(a ^ (index * 0xD6E8FEB86659FD93ull + 0x632BE59BD9B4E019ull));
  return Rng(mix2.next());
}

double draw(const Distribution& d, Rng& rng) {
  switch (d.kind) {
    case Distribution::Kind::uniform:
      return d.a + (d.b - d.a) * rng.uniform01();
    case Distribution::Kind::normal:
      return d.a + d.b * rng.normal01();
    case Distribution::Kind::log_uniform:
      return d.a * std::exp(std::log(d.b / d.a) * rng.uniform01());
  }
  return 0.0;
}

std::string format_value(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string run_id(const std::string& scenario, const std::string& backend, const std::vector<std::string>& set) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto feed = [&](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 0x100000001b3ull;
    }
    h ^= 0xff;  // separator: ("ab","c") and ("a","bc") differ
    h *= 0x100000001b3ull;
  };
  feed(scenario);
  feed(backend);
  for (const auto& s : set) feed(s);
  char buf[20];
  std::snprintf(buf, sizeof buf, "%012llx", static_cast<unsigned long long>(h & 0xffffffffffffull));
  return buf;
}

nlohmann::json scenario_document(const std::string& scenario_file) {
  nlohmann::json doc = detail::parse_strict(detail::read_config_file(scenario_file), scenario_file);
  if (doc.is_object() && doc.contains("robot") && doc["robot"].is_string()) {
    std::filesystem::path p = doc["robot"].get<std::string>();
    if (p.is_relative()) p = std::filesystem::path(scenario_file).parent_path() / p;
    try {
      doc["robot"] = detail::parse_strict(detail::read_config_file(p.string()), p.string());
    } catch (const ConfigError&) {
      // Left as the path: loading the scenario reports the robot file's error in its own words.
    }
  }
  return doc;
}

namespace {

// Every concrete key matching @p key ("*" = every element of an array or member of an object)
// in @p doc, with the value there (null where the path does not exist, for keys without "*").
void match(const nlohmann::json* node, const std::vector<std::string>& parts, std::size_t i, const std::string& prefix,
           std::vector<std::pair<std::string, const nlohmann::json*>>& out) {
  if (i == parts.size()) {
    out.emplace_back(prefix, node);
    return;
  }
  const std::string& p = parts[i];
  const std::string sep = prefix.empty() ? "" : ".";
  if (p == "*") {
    if (!node) return;
    if (node->is_array())
      for (std::size_t k = 0; k < node->size(); ++k)
        match(&(*node)[k], parts, i + 1, prefix + sep + std::to_string(k), out);
    else if (node->is_object())
      for (auto it = node->begin(); it != node->end(); ++it) match(&*it, parts, i + 1, prefix + sep + it.key(), out);
    return;
  }
  const nlohmann::json* child = nullptr;
  if (node && node->is_object() && node->contains(p)) child = &(*node)[p];
  else if (node && node->is_array() && !p.empty() && p.find_first_not_of("0123456789") == std::string::npos &&
           std::stoul(p) < node->size())
    child = &(*node)[std::stoul(p)];
  match(child, parts, i + 1, prefix + sep + p, out);
}

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

struct Concrete {
  std::string key;
  std::size_t param;  ///< index into spec.random
  double base = 1.0;  ///< the scenario's value (scale, offset)
};

}  // namespace

Plan expand(const Spec& spec, const nlohmann::json& scenario_doc) {
  Plan plan;
  IssueList issues;
  // The fixed overrides apply first: a scaled value is relative to the value the run would have.
  nlohmann::json doc = scenario_doc;
  for (const auto& a : spec.set) {
    try {
      apply_override(doc, a, spec.scenario);
    } catch (const ConfigError& e) {
      issues.add_all(e.issues());
    }
  }
  issues.throw_if_any();
  for (const auto& a : spec.grid) plan.value_columns.push_back(a.key);
  plan.grid_columns = plan.value_columns.size();
  std::vector<Concrete> concrete;
  for (std::size_t p = 0; p < spec.random.size(); ++p) {
    const RandomParam& rp = spec.random[p];
    std::vector<std::pair<std::string, const nlohmann::json*>> found;
    match(&doc, split(rp.key), 0, "", found);
    if (found.empty()) {
      issues.add({spec.file, rp.pointer, "\"*\" matches nothing in the scenario",
                  "a key whose \"*\" level is a list or an object", "\"" + rp.key + "\"",
                  "check the key against the scenario (robot.* keys address the robot file)"});
      continue;
    }
    for (const auto& [k, v] : found) {
      Concrete c{k, p, 1.0};
      if (rp.scale || rp.offset) {
        if (!v || !v->is_number()) {
          issues.add({spec.file, rp.pointer,
                      std::string(rp.scale ? "\"scale\"" : "\"offset\"") + " needs a number in the scenario",
                      "a key holding a number",
                      "\"" + k + "\" is " + (v ? detail::describe_json(*v) : std::string("absent")),
                      "give the value itself (no \"scale\")"});
          continue;
        }
        c.base = v->get<double>();
      }
      concrete.push_back(c);
      plan.value_columns.push_back(k);
    }
  }
  issues.throw_if_any();
  // Grid points in row-major order: the last axis varies fastest.
  std::size_t grid_points = 1;
  for (const auto& a : spec.grid) grid_points *= a.values.size();
  const std::size_t samples = std::max<std::size_t>(1, spec.samples);
  bool robot_keys = false;
  for (const auto& c : plan.value_columns) robot_keys = robot_keys || c.rfind("robot.", 0) == 0;
  for (const auto& a : spec.set) robot_keys = robot_keys || a.rfind("robot.", 0) == 0;
  // A robot given as a path must be inlined before one of its values can be set.
  const nlohmann::json& given_robot = scenario_doc.contains("robot") ? scenario_doc["robot"] : nlohmann::json();
  std::string inline_robot;
  if (robot_keys && given_robot.is_object()) inline_robot = "robot=" + given_robot.dump();
  std::size_t index = 0;
  for (std::size_t g = 0; g < grid_points; ++g) {
    std::vector<nlohmann::json> grid_values(spec.grid.size());
    std::size_t rest = g;
    for (std::size_t a = spec.grid.size(); a-- > 0;) {
      grid_values[a] = spec.grid[a].values[rest % spec.grid[a].values.size()];
      rest /= spec.grid[a].values.size();
    }
    for (std::size_t s = 0; s < samples; ++s) {
      const std::size_t point = g * samples + s;
      std::vector<nlohmann::json> values = grid_values;
      Rng rng = point_rng(spec.seed, point);
      for (const auto& c : concrete) {
        const RandomParam& rp = spec.random[c.param];
        const double x = draw(rp.dist, rng);
        values.emplace_back(rp.scale ? c.base * x : rp.offset ? c.base + x : x);
      }
      std::vector<std::string> set;
      if (!inline_robot.empty()) set.push_back(inline_robot);
      set.insert(set.end(), spec.set.begin(), spec.set.end());
      for (std::size_t k = 0; k < values.size(); ++k) {
        const nlohmann::json& v = values[k];
        set.push_back(plan.value_columns[k] + "=" + v.dump());
      }
      for (const auto& b : spec.backends) {
        RunPoint r;
        r.index = index++;
        r.point = point;
        r.grid_point = g;
        r.sample = s;
        r.backend = b;
        r.values = values;
        r.set = set;
        r.id = run_id(spec.scenario, b, set);
        plan.runs.push_back(std::move(r));
      }
    }
  }
  return plan;
}

}  // namespace zmpctl::sweep
