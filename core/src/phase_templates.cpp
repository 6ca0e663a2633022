#include "phase_templates.hpp"

#include <functional>
#include <set>

#include "cop_position.hpp"
#include "json_reader.hpp"
#include "json_text.hpp"

namespace zmpctl::detail {

namespace {

std::string swap_sides(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (s.compare(i, 4, "left") == 0) {
      out += "right";
      i += 4;
    } else if (s.compare(i, 5, "right") == 0) {
      out += "left";
      i += 5;
    } else {
      out += s[i++];
    }
  }
  return out;
}

nlohmann::json swap_strings(const nlohmann::json& j) {
  if (j.is_string()) return swap_sides(j.get<std::string>());
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& e : j) out.push_back(swap_strings(e));
    return out;
  }
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) out[swap_sides(it.key())] = swap_strings(it.value());
    return out;
  }
  return j;
}

void negate_number(nlohmann::json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j[key].is_number()) j[key] = -j[key].get<double>();
}

void mirror_guard(nlohmann::json& g) {
  if (!g.is_object()) return;
  if (g.contains("signal") && g["signal"].is_string() && is_lateral_signal(g["signal"].get<std::string>())) {
    const bool above = g.contains("above"), below = g.contains("below");
    // A threshold that is neither a number nor a foot-relative position (cop_position.hpp)
    // stays as written: the guard reader reports it.
    auto mirrorable = [&](const char* k) { return g[k].is_number() || is_foot_relative(g[k]); };
    if ((above && !mirrorable("above")) || (below && !mirrorable("below"))) return;
    if (above && !below) {
      g["below"] = g["above"];
      mirror_cop_position(g["below"]);
      g.erase("above");
    } else if (below && !above) {
      g["above"] = g["below"];
      mirror_cop_position(g["above"]);
      g.erase("below");
    }
  }
  for (const char* k : {"all", "any"})
    if (g.contains(k) && g[k].is_array())
      for (auto& c : g[k]) mirror_guard(c);
}

void mirror_reference(const std::string& channel, nlohmann::json& ref) {
  if (!ref.is_object()) return;
  const std::string from = ref.contains("from") && ref["from"].is_string() ? ref["from"].get<std::string>() : channel;
  if (!is_lateral_signal(from)) return;
  if (ref.contains("value") && is_foot_relative(ref["value"])) mirror_cop_position(ref["value"]);
  negate_number(ref, "value");
  if (ref.contains("params") && ref["params"].is_object()) {
    auto& p = ref["params"];
    negate_number(p, "then_rate");
    if (p.contains("segments") && p["segments"].is_array())
      for (auto& seg : p["segments"]) {
        if (seg.is_object() && seg.contains("to") && is_foot_relative(seg["to"])) mirror_cop_position(seg["to"]);
        negate_number(seg, "to");
        negate_number(seg, "delta");
      }
  }
}

}  // namespace

bool is_lateral_signal(const std::string& s) {
  if (s == "cop" || s == "cop_static" || s == "com_x" || s == "phi" || s == "phi_dot") return true;
  return s.rfind("foot.", 0) == 0 && s.size() > 4 && s.compare(s.size() - 4, 4, ".cop") == 0;
}

nlohmann::json mirror_phase(const nlohmann::json& phase) {
  nlohmann::json m = swap_strings(phase);
  if (m.contains("exits") && m["exits"].is_array())
    for (auto& e : m["exits"])
      if (e.is_object() && e.contains("when")) mirror_guard(e["when"]);
  if (m.contains("laws") && m["laws"].is_object())
    for (auto& law : m["laws"])
      if (law.is_object() && law.contains("references") && law["references"].is_object())
        for (auto it = law["references"].begin(); it != law["references"].end(); ++it)
          mirror_reference(it.key(), it.value());
  return m;
}

nlohmann::json expand_phase_templates(const nlohmann::json& phases, const std::string& file, IssueList& issues) {
  if (!phases.is_object()) return phases;
  nlohmann::json out = nlohmann::json::object();
  std::set<std::string> in_progress;
  std::function<nlohmann::json(const std::string&)> expand = [&](const std::string& name) -> nlohmann::json {
    const nlohmann::json& p = phases[name];
    const std::string ptr = "/phases/" + pointer_token(name);
    if (!p.is_object() || !p.contains("base")) return p;
    if (out.contains(name)) return out[name];
    if (!p["base"].is_string()) {
      issues.add({file, ptr + "/base", "wrong type", "the name of another phase", describe_json(p["base"]), ""});
      return nlohmann::json::object();
    }
    const std::string base = p["base"].get<std::string>();
    if (!phases.contains(base)) {
      std::vector<std::string> names;
      for (auto it = phases.begin(); it != phases.end(); ++it) names.push_back(it.key());
      const std::string near = did_you_mean_hint(base, names);
      issues.add({file, ptr + "/base", "unknown base phase", "the name of another phase", "\"" + base + "\"", near});
      return nlohmann::json::object();
    }
    if (in_progress.count(name)) {
      issues.add({file, ptr + "/base", "phase templates form a cycle", "a base that does not lead back to this phase",
                  "\"" + base + "\"", "break the cycle"});
      return nlohmann::json::object();
    }
    if (in_progress.size() >= kMaxJsonDepth) {
      issues.add({file, ptr + "/base", "chain of phase templates too long",
                  "at most " + std::to_string(kMaxJsonDepth) + " phases each based on the next", "more", ""});
      return nlohmann::json::object();
    }
    in_progress.insert(name);
    nlohmann::json result = expand(base);
    in_progress.erase(name);
    result.erase("description");
    if (p.contains("mirror")) {
      if (!p["mirror"].is_boolean())
        issues.add({file, ptr + "/mirror", "wrong type", "true or false", describe_json(p["mirror"]), ""});
      else if (p["mirror"].get<bool>()) result = mirror_phase(result);
    }
    // Keys given beside "base" replace the base's (e.g. a phase's own "exits").
    for (auto it = p.begin(); it != p.end(); ++it)
      if (it.key() != "base" && it.key() != "mirror" && it.key() != "override") result[it.key()] = it.value();
    if (p.contains("override")) {
      if (!p["override"].is_object()) {
        issues.add({file, ptr + "/override", "wrong type", "an object of \"dotted.path\": value",
                    describe_json(p["override"]), ""});
      } else {
        for (auto it = p["override"].begin(); it != p["override"].end(); ++it) {
          nlohmann::json* node = &result;
          std::string key = it.key();
          std::size_t start = 0;
          bool ok = true;
          while (ok) {
            const auto dot = key.find('.', start);
            const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
            if (node->is_array()) {
              char* end = nullptr;
              const unsigned long idx = std::strtoul(part.c_str(), &end, 10);
              if (part.empty() || *end != '\0' || idx >= node->size()) ok = false;
              else node = &(*node)[idx];
            } else if (node->is_object() && node->contains(part)) {
              node = &(*node)[part];
            } else {
              ok = false;
            }
            if (dot == std::string::npos) break;
            start = dot + 1;
          }
          if (!ok)
            issues.add({file, ptr + "/override/" + pointer_token(key), "override path not found in the base phase",
                        "a dotted path to an existing value, e.g. laws.shift.params.kp", "\"" + key + "\"", ""});
          else *node = it.value();
        }
      }
    }
    out[name] = result;
    return result;
  };
  for (auto it = phases.begin(); it != phases.end(); ++it) out[it.key()] = expand(it.key());
  return out;
}

}  // namespace zmpctl::detail
