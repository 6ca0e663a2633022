#include "cop_position.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "json_reader.hpp"

namespace zmpctl::detail {

namespace {

constexpr const char* kForms = "{\"foot\": \"left\", \"offset_m\": -0.01} or {\"foot\": \"left\", \"fraction\": 0.8}";

std::string metres(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x << " m";
  return s.str();
}

double foot_centre(const RobotModel& robot, const Foot& f) {
  return 0.5 * (robot.load_cells()[f.inner_cell].position_m.x + robot.load_cells()[f.outer_cell].position_m.x);
}

const char* side_name(Side s) {
  switch (s) {
    case Side::left:
      return "left";
    case Side::right:
      return "right";
    case Side::center:
      break;
  }
  return "center";
}

bool is_cop_signal(const nlohmann::json& s) {
  return s.is_string() && (s.get<std::string>() == "cop" || s.get<std::string>() == "cop_static");
}

struct Resolver {
  const RobotModel* robot;
  const std::string& file;
  IssueList& issues;

  // Replace j[key] (if foot-relative) by its value; pointer is that of j.
  void at(nlohmann::json& j, const std::string& key, const std::string& pointer) {
    if (!j.is_object() || !j.contains(key) || !is_foot_relative(j[key])) return;
    const std::string ptr = pointer + "/" + pointer_token(key);
    std::optional<double> v = robot ? resolve_cop_position(j[key], *robot, file, ptr, issues) : std::optional(0.0);
    j[key] = v.value_or(0.0);
  }

  void guard(nlohmann::json& g, const std::string& pointer) {
    if (!g.is_object()) return;
    if (g.contains("signal") && is_cop_signal(g["signal"])) {
      at(g, "above", pointer);
      at(g, "below", pointer);
    }
    for (const char* k : {"all", "any"})
      if (g.contains(k) && g[k].is_array())
        for (std::size_t i = 0; i < g[k].size(); ++i) guard(g[k][i], pointer + "/" + k + "/" + std::to_string(i));
  }

  void reference(nlohmann::json& ref, const std::string& pointer) {
    if (!ref.is_object()) return;
    at(ref, "value", pointer);
    if (!ref.contains("params") || !ref["params"].is_object()) return;
    auto& p = ref["params"];
    if (!p.contains("segments") || !p["segments"].is_array()) return;
    for (std::size_t i = 0; i < p["segments"].size(); ++i)
      at(p["segments"][i], "to", pointer + "/params/segments/" + std::to_string(i));
  }
};

}  // namespace

bool is_foot_relative(const nlohmann::json& v) { return v.is_object() && v.contains("foot"); }

void mirror_cop_position(nlohmann::json& v) {
  if (v.is_number()) v = -v.get<double>();
  else if (is_foot_relative(v) && v.contains("offset_m") && v["offset_m"].is_number())
    v["offset_m"] = -v["offset_m"].get<double>();
}

std::optional<double> resolve_cop_position(const nlohmann::json& v, const RobotModel& robot, const std::string& file,
                                           const std::string& pointer, IssueList& issues) {
  const std::size_t before = issues.issues().size();
  JsonReader r(v, file, pointer, issues);
  if (!r.ok()) return std::nullopt;
  r.allow("description");
  r.allow("offset_m");
  r.allow("fraction");
  const std::string name = r.string("foot", std::nullopt);
  const bool has_offset = r.has("offset_m"), has_fraction = r.has("fraction");
  double offset = 0.0, fraction = 0.0;
  if (has_offset) offset = r.number("offset_m", std::nullopt, Range::between(-1.0, 1.0), "metres in the CoP frame");
  if (has_fraction) fraction = r.number("fraction", std::nullopt, Range::any(), "0 = midpoint, 1 = the foot's centre");
  if (has_offset == has_fraction)
    r.error(has_offset ? "fraction" : "", has_offset ? "both offset_m and fraction" : "neither offset_m nor fraction",
            kForms, describe_json(v), has_offset ? "remove one of the two" : "add offset_m or fraction");
  r.finish();
  if (issues.issues().size() != before) return std::nullopt;

  // The foot: by name, or by side.
  const auto& feet = robot.feet();
  const Foot* foot = nullptr;
  for (const auto& f : feet)
    if (f.name == name || (f.side != Side::center && name == side_name(f.side))) foot = &f;
  if (!foot) {
    std::vector<std::string> names;
    std::string list;
    for (const auto& f : feet) {
      names.push_back(f.name);
      list += (list.empty() ? "" : ", ") + f.name;
      if (f.side != Side::center) {
        names.emplace_back(side_name(f.side));
        list += std::string(" (") + side_name(f.side) + ")";
      }
    }
    const std::string near = did_you_mean_hint(name, names);
    issues.add({file, pointer + "/foot", "robot \"" + robot.name() + "\" has no such foot",
                list.empty() ? "a robot with feet" : "one of its feet: " + list, "\"" + name + "\"",
                near.empty() ? "name a foot of the robot file, or write the position as a number" : near});
    return std::nullopt;
  }
  const double centre = foot_centre(robot, *foot);
  double x = centre + offset;
  if (has_fraction) {
    if (feet.size() != 2) {
      issues.add({file, pointer + "/fraction", "a fraction needs a robot with two feet",
                  "offset_m on a robot with " + std::to_string(feet.size()) + " foot/feet", "fraction",
                  "write {\"foot\": \"" + name + "\", \"offset_m\": ...}"});
      return std::nullopt;
    }
    const double mid = 0.5 * (foot_centre(robot, feet[0]) + foot_centre(robot, feet[1]));
    x = mid + fraction * (centre - mid);
  }
  x = std::round(x * 1e9) / 1e9;  // the nanometre: decimals resolve to the double of the number written out

  double lo = INFINITY, hi = -INFINITY;
  for (const auto& c : robot.load_cells()) {
    lo = std::min(lo, c.position_m.x);
    hi = std::max(hi, c.position_m.x);
  }
  if (!(x >= lo && x <= hi)) {
    issues.add({file, pointer + (has_fraction ? "/fraction" : "/offset_m"), "outside the support polygon",
                "a position between the outermost load cells of robot \"" + robot.name() + "\", " + metres(lo) +
                    " .. " + metres(hi),
                "resolves to " + metres(x) + " (foot \"" + foot->name + "\" centre " + metres(centre) + ")",
                has_fraction ? "a smaller fraction" : "an offset that keeps the position on the feet"});
    return std::nullopt;
  }
  return x;
}

void resolve_cop_positions(nlohmann::json& phases, nlohmann::json* success, nlohmann::json* initial,
                           const RobotModel* robot, const std::string& file, IssueList& issues) {
  Resolver res{robot, file, issues};
  if (phases.is_object())
    for (auto it = phases.begin(); it != phases.end(); ++it) {
      auto& p = it.value();
      if (!p.is_object()) continue;
      const std::string ptr = "/phases/" + pointer_token(it.key());
      if (p.contains("exits") && p["exits"].is_array())
        for (std::size_t i = 0; i < p["exits"].size(); ++i)
          if (p["exits"][i].is_object() && p["exits"][i].contains("when"))
            res.guard(p["exits"][i]["when"], ptr + "/exits/" + std::to_string(i) + "/when");
      if (p.contains("laws") && p["laws"].is_object())
        for (auto lt = p["laws"].begin(); lt != p["laws"].end(); ++lt)
          if (lt.value().is_object() && lt.value().contains("references") && lt.value()["references"].is_object()) {
            auto& refs = lt.value()["references"];
            if (refs.contains("cop"))
              res.reference(refs["cop"], ptr + "/laws/" + pointer_token(lt.key()) + "/references/cop");
          }
    }
  if (success && success->is_array())
    for (std::size_t i = 0; i < success->size(); ++i) {
      auto& c = (*success)[i];
      if (c.is_object() && c.contains("signal") && is_cop_signal(c["signal"])) {
        res.at(c, "above", "/success/" + std::to_string(i));
        res.at(c, "below", "/success/" + std::to_string(i));
      }
    }
  if (initial) res.at(*initial, "cop_m", "/initial");
}

}  // namespace zmpctl::detail
