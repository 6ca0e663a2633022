#include "zmpctl/host/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "cop_position.hpp"
#include "json_reader.hpp"
#include "json_text.hpp"
#include "phase_templates.hpp"
#include "zmpctl/host/signal.hpp"

namespace zmpctl {

using detail::JsonReader;
using detail::Range;
namespace fs = std::filesystem;

const PhaseSpec* Scenario::phase(const std::string& name) const {
  for (const auto& p : phases)
    if (p.name == name) return &p;
  return nullptr;
}

namespace {
// "a.b~c/d" -> "/a/b~0c~1d" (RFC 6901 escapes in each key).
std::string pointer_from_dotted(const std::string& key) {
  std::string p;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    p += "/" + detail::pointer_token(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return p;
}
}  // namespace

void apply_override(nlohmann::json& doc, const std::string& assignment, const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(ConfigIssue{"--set " + assignment, "", "malformed override",
                                  "KEY=VALUE, e.g. environment.slope_rad=0.2", "\"" + assignment + "\"", ""});
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  std::size_t parts = 1;
  for (char c : key) parts += c == '.' ? 1 : 0;
  if (parts > detail::kMaxJsonDepth)
    throw ConfigError(ConfigIssue{"--set " + assignment.substr(0, std::min<std::size_t>(eq, 80)), "",
                                  "override key too deep",
                                  "at most " + std::to_string(detail::kMaxJsonDepth) + " dot-separated keys",
                                  std::to_string(parts) + " keys", ""});
  nlohmann::json value;
  try {
    const std::string shown = text.size() > 60 ? text.substr(0, 57) + "..." : text;
    value = detail::parse_strict(text, "--set " + key + "=" + shown, pointer_from_dotted(key));
  } catch (const ConfigError& e) {
    // Not JSON at all: a bare word is a string. JSON that is refused (a number beyond a
    // double, a duplicate key, too deep a nesting) is an error, never silently a string.
    if (e.issues().size() != 1 || e.issues().front().message != "invalid JSON") throw;
    value = text;
    try {
      (void)value.dump();
    } catch (const nlohmann::json::exception&) {
      throw ConfigError(ConfigIssue{"--set " + key + "=...", pointer_from_dotted(key), "value is not valid UTF-8",
                                    "JSON, or a string of UTF-8 text", "bytes that are not UTF-8", ""});
    }
  }
  nlohmann::json* node = &doc;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty())
      throw ConfigError(ConfigIssue{file, "", "malformed override key", "dot-separated keys, e.g. run.duration_s",
                                    "\"" + key + "\"", ""});
    if (node->is_array()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(part);
      } catch (...) {
        throw ConfigError(ConfigIssue{file, "", "override indexes an array with a non-number", "an index",
                                      "\"" + part + "\" in " + key, ""});
      }
      if (idx >= node->size())
        throw ConfigError(ConfigIssue{file, "", "override index out of range", "< " + std::to_string(node->size()),
                                      part + " in " + key, ""});
      node = &(*node)[idx];
    } else {
      if (!node->is_object()) *node = nlohmann::json::object();
      node = &(*node)[part];
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  *node = value;
}

namespace {

nlohmann::json read_json_file(const std::string& path) {
  return detail::parse_strict(detail::read_config_file(path), path);
}

PluginSpec read_plugin(JsonReader& parent, const std::string& key, bool required,
                       std::optional<std::string> default_plugin = std::nullopt) {
  PluginSpec spec;
  spec.pointer = parent.pointer_of(key);
  auto r = parent.object(key, required);
  if (!r) {
    if (default_plugin) spec.plugin = *default_plugin;
    return spec;
  }
  spec.plugin = r->string("plugin", default_plugin);
  if (const auto* p = r->raw("params")) {
    if (!p->is_object()) r->error("params", "wrong type", "an object", detail::describe_json(*p));
    else spec.params = *p;
  }
  r->allow("description");
  r->finish();
  return spec;
}

GuardSpec read_guard(const nlohmann::json& j, const std::string& file, const std::string& pointer, IssueList& issues) {
  GuardSpec g;
  g.pointer = pointer;
  JsonReader r(j, file, pointer, issues);
  if (!r.ok()) return g;
  static const std::vector<std::string> kinds = {"after_s",        "signal",  "touchdown", "liftoff",
                                                 "reference_done", "entered", "all",       "any"};
  std::string kind;
  for (const auto& k : kinds)
    if (r.has(k)) {
      if (!kind.empty() && !(kind == "signal")) {
        r.error(k, "a guard has one kind",
                "one of after_s, signal (+ above/below), touchdown, liftoff, reference_done, entered, all, any",
                "both \"" + kind + "\" and \"" + k + "\"", "combine guards with \"all\" or \"any\"");
      }
      if (kind.empty()) kind = k;
    }
  if (kind.empty()) {
    r.error("", "empty guard",
            "one of after_s, signal (+ above/below), touchdown, liftoff, reference_done, entered, all, any",
            detail::describe_json(j), "");
    r.finish();
    return g;
  }
  if (kind == "after_s") {
    g.kind = GuardSpec::Kind::after;
    g.value = r.number("after_s", std::nullopt, Range::non_negative(), "seconds since the phase was entered");
  } else if (kind == "signal") {
    g.signal = r.string("signal", std::nullopt);
    const bool above = r.has("above"), below = r.has("below");
    if (above == below)
      r.error("", "a signal guard needs exactly one of \"above\" or \"below\"", "{\"signal\": ..., \"above\": x}",
              detail::describe_json(j), "");
    g.kind = above ? GuardSpec::Kind::above : GuardSpec::Kind::below;
    g.value = r.number(above ? "above" : "below", 0.0);
    r.allow(above ? "below" : "above");
  } else if (kind == "touchdown" || kind == "liftoff") {
    g.kind = kind == "touchdown" ? GuardSpec::Kind::touchdown : GuardSpec::Kind::liftoff;
    g.signal = r.string(kind, std::nullopt);
    if (kind == "touchdown")
      g.min_height_m = r.number("min_height_m", 0.0, Range::non_negative(),
                                "the guard is armed once the foot has risen above this height in the phase");
  } else if (kind == "entered") {
    g.kind = GuardSpec::Kind::entered;
    g.signal = r.string("entered", std::nullopt);
    const double n = r.number("at_least", 1.0, Range{1.0, 1e9, false}, "number of times the phase was entered");
    if (n != std::floor(n)) r.error("at_least", "not an integer", "a positive integer", std::to_string(n));
    g.value = n;
  } else if (kind == "reference_done") {
    g.kind = GuardSpec::Kind::reference_done;
    g.signal = r.string(kind, std::nullopt);
  } else {
    g.kind = kind == "all" ? GuardSpec::Kind::all : GuardSpec::Kind::any;
    const auto* arr = r.raw(kind);
    if (!arr->is_array() || arr->empty()) {
      r.error(kind, "wrong type", "a non-empty array of guards", detail::describe_json(*arr));
    } else {
      for (std::size_t i = 0; i < arr->size(); ++i)
        g.children.push_back(read_guard((*arr)[i], file, r.pointer_of(kind) + "/" + std::to_string(i), issues));
    }
  }
  r.finish();
  return g;
}

constexpr const char* kSuccessForms =
    "one of {\"steps_at_least\": n}, {\"signal\": S, \"below\" | \"above\" | \"abs_below\": x}, {\"reached\": phase}";

/// "success": [check, ...]. Signal names are resolved against @p robot (nullptr: the robot did
/// not load, and its own error is enough); phase names are checked once the phases are read.
std::vector<SuccessCheckSpec> read_success(const nlohmann::json& j, const std::string& file, const RobotModel* robot,
                                           IssueList& issues) {
  std::vector<SuccessCheckSpec> checks;
  if (!j.is_array()) {
    issues.add({file, "/success", "wrong type",
                "an array of checks, e.g. [{\"steps_at_least\": 4}, {\"signal\": \"phi\", \"abs_below\": 0.01}]",
                detail::describe_json(j), ""});
    return checks;
  }
  for (std::size_t i = 0; i < j.size(); ++i) {
    SuccessCheckSpec c;
    c.pointer = "/success/" + std::to_string(i);
    c.given = j[i];
    const std::size_t issues_before = issues.issues().size();
    JsonReader r(j[i], file, c.pointer, issues);
    if (!r.ok()) continue;
    r.allow("description");
    std::vector<std::string> kinds;
    for (const char* k : {"steps_at_least", "signal", "reached"})
      if (r.has(k)) kinds.emplace_back(k);
    if (kinds.size() > 1) {
      r.error(kinds[1], "a check has one kind", kSuccessForms, "both \"" + kinds[0] + "\" and \"" + kinds[1] + "\"",
              "write each check as its own entry of the list");
      continue;
    }
    // A key that is none of these is reported by finish() as unknown, with did-you-mean; the
    // structural messages below are only for objects whose keys are all known.
    static const std::vector<std::string> kKeys = {"description", "steps_at_least", "signal",   "reached",
                                                   "below",       "above",          "abs_below"};
    bool unknown = false;
    for (auto it = j[i].begin(); it != j[i].end(); ++it)
      unknown = unknown || std::find(kKeys.begin(), kKeys.end(), it.key()) == kKeys.end();
    if (kinds.empty()) {
      for (const auto& k : kKeys) r.allow(k);  // an unknown key is named by finish(), with did-you-mean
      if (!unknown) r.error("", "missing the kind of check", kSuccessForms, detail::describe_json(j[i]));
      r.finish();
      continue;
    }
    const std::string& kind = kinds.front();
    if (kind == "steps_at_least") {
      c.kind = SuccessCheckSpec::Kind::steps_at_least;
      c.value = r.number("steps_at_least", std::nullopt, Range::between(0.0, 1e9),
                         "steps completed (the swing foot rose and landed again)");
      if (c.value != std::floor(c.value))
        r.error("steps_at_least", "not an integer", "a non-negative integer",
                detail::describe_json(j[i].at("steps_at_least")));
    } else if (kind == "reached") {
      c.kind = SuccessCheckSpec::Kind::reached;
      c.name = r.string("reached", std::nullopt);
    } else {
      c.name = r.string("signal", std::nullopt);
      std::vector<std::string> tests;
      for (const char* k : {"below", "above", "abs_below"})
        if (r.has(k)) tests.emplace_back(k);
      if (tests.empty() && unknown) {
        for (const char* k : {"below", "above", "abs_below"}) r.allow(k);  // finish() names the unknown key
      } else if (tests.size() != 1) {
        r.error(tests.empty() ? "" : tests[1],
                "a signal check needs exactly one of \"below\", \"above\" or \"abs_below\"",
                "{\"signal\": S, \"below\": x}", detail::describe_json(j[i]), "");
        for (const char* k : {"below", "above", "abs_below"}) r.allow(k);
      } else {
        const std::string& t = tests.front();
        c.kind = t == "below"   ? SuccessCheckSpec::Kind::below
                 : t == "above" ? SuccessCheckSpec::Kind::above
                                : SuccessCheckSpec::Kind::abs_below;
        c.value = r.number(t, std::nullopt, t == "abs_below" ? Range::positive() : Range::any(),
                           "the signal's value at the end of the run, in its SI unit");
      }
      SignalRef probe;
      if (robot && j[i].at("signal").is_string() && !SignalRef::resolve(c.name, *robot, probe))
        issues.add({file, c.pointer + "/signal", "unknown signal", "a signal such as cop, phi, com_x, theta.<joint>",
                    "\"" + c.name + "\"", did_you_mean_hint(c.name, SignalRef::all_names(*robot))});
    }
    r.finish();
    if (issues.issues().size() == issues_before) checks.push_back(std::move(c));
  }
  return checks;
}

}  // namespace

Scenario load_scenario(const std::string& path, const LoadOptions& options) {
  return load_scenario_json(read_json_file(path), path, options);
}

Scenario load_scenario_json(nlohmann::json doc, const std::string& file, const LoadOptions& options) {
  Scenario s;
  s.file = file;
  s.overrides = options.set;
  for (const auto& a : options.set) apply_override(doc, a, file);

  IssueList issues;
  JsonReader root(doc, file, "", issues);
  if (!root.ok()) issues.throw_if_any();
  s.description = root.string("description", "");

  // Robot: a path (relative to the scenario) or an inline description.
  nlohmann::json robot_doc;
  std::string robot_file = file;
  std::string robot_prefix = "/robot";
  if (const auto* r = root.raw("robot")) {
    if (r->is_string()) {
      fs::path p = r->get<std::string>();
      if (p.is_relative() && !file.empty()) p = fs::path(file).parent_path() / p;
      try {
        robot_doc = read_json_file(p.string());
        robot_file = p.string();
        robot_prefix = "";
      } catch (const ConfigError& e) {
        const ConfigIssue& first = e.issues().front();
        if (first.pointer.empty() && first.message != "invalid JSON" && e.issues().size() == 1)
          // Could not be read at all: the place to fix is the scenario's "robot".
          root.error("robot", "cannot read the robot description (" + p.string() + ": " + first.message + ")",
                     "a path to a robot file, e.g. ../robots/biped5_xf07.json", "\"" + r->get<std::string>() + "\"",
                     "paths are relative to the scenario file");
        else issues.add_all(e.issues());  // inside the robot file: its own file, pointer and line
      }
    } else if (r->is_object()) {
      robot_doc = *r;
    } else {
      root.error("robot", "wrong type", "a path (string) or an inline robot description (object)",
                 detail::describe_json(*r));
    }
  } else {
    root.error("robot", "missing required key", "a path to a robot description", "nothing",
               "e.g. \"../robots/single_link_l010.json\"");
  }
  bool robot_ok = false;
  if (!robot_doc.is_null()) {
    try {
      s.robot = RobotModel::from_json(robot_doc, robot_file, robot_prefix);
      robot_ok = true;
    } catch (const ConfigError& e) {
      issues.add_all(e.issues());
    }
  }

  // CoP positions relative to the feet (cop_position.hpp) in the success checks and the initial
  // posture become numbers here, in the phases once their templates are expanded; the resolved
  // config keeps them as written (its inline robot resolves them again).
  const nlohmann::json as_written = doc;
  {
    nlohmann::json no_phases;
    detail::resolve_cop_positions(no_phases, doc.contains("success") ? &doc["success"] : nullptr,
                                  doc.contains("initial") ? &doc["initial"] : nullptr, robot_ok ? &s.robot : nullptr,
                                  file, issues);
  }

  // Environment.
  if (auto env = root.object("environment", false)) {
    Environment& e = s.environment;
    e.slope_rad = env->number("slope_rad", 0.0, Range::between(-0.6, 0.6), "ground slope in radians (tilted gravity)");
    e.gravity_mps2 = env->number("gravity_mps2", 9.81, Range::non_negative());
    e.external_force_n = env->vec2("external_force_n", Vec2{});
    e.external_force_link = env->string("external_force_link", "body");
    e.friction = env->number("friction", 1.0, Range::non_negative());
    e.contact = env->string("contact", "unilateral", {"unilateral", "welded"}) == "welded" ? ContactMode::welded
                                                                                           : ContactMode::unilateral;
    if (robot_ok && s.robot.link_index(e.external_force_link) == RobotModel::npos &&
        (e.external_force_n.x != 0.0 || e.external_force_n.y != 0.0)) {
      const std::string near = did_you_mean_hint(e.external_force_link, s.robot.link_names());
      env->error("external_force_link", "unknown link", "a link of robot \"" + s.robot.name() + "\"",
                 "\"" + e.external_force_link + "\"", near);
    }
    env->allow("description");
    env->finish();
  }

  // Backend: one parameter block per backend; --backend picks another.
  s.backend_name = options.backend.empty() ? root.string("backend", "ode") : options.backend;
  root.allow("backend");
  std::vector<std::string> backend_names;
  if (auto b = root.object("backends", true); b && b->ok()) {
    for (auto it = doc["backends"].begin(); it != doc["backends"].end(); ++it) {
      backend_names.push_back(it.key());
      b->allow(it.key());
      if (!it.value().is_object())
        b->error(it.key(), "wrong type", "an object of backend parameters", detail::describe_json(it.value()));
    }
    const std::string near = did_you_mean(s.backend_name, backend_names);
    if (doc["backends"].contains(s.backend_name) && doc["backends"][s.backend_name].is_object()) {
      s.backend.plugin = s.backend_name;
      s.backend.params = doc["backends"][s.backend_name];
      s.backend.pointer = "/backends/" + detail::pointer_token(s.backend_name);
    } else if (!doc["backends"].contains(s.backend_name) && near.empty() && !s.backend_name.empty()) {
      // A backend the file has no block for (e.g. one a user wrote, picked with --backend): its
      // parameters' defaults, an empty block. A name close to one of the file's blocks is taken
      // for a typo of it instead (below).
      s.backend.plugin = s.backend_name;
      s.backend.params = nlohmann::json::object();
      s.backend.pointer = "/backends/" + detail::pointer_token(s.backend_name);
    } else {
      // Named, so that what follows (the plugin lookup) speaks of this backend, not of "".
      s.backend.plugin = s.backend_name;
      s.backend.pointer = "/backends/" + detail::pointer_token(s.backend_name);
      std::string list;
      for (const auto& n : backend_names) list += (list.empty() ? "" : ", ") + n;
      issues.add({file, "/backends/" + detail::pointer_token(s.backend_name),
                  options.backend.empty() ? "no parameter block for the selected backend"
                                          : "no parameter block for --backend " + s.backend_name,
                  "one of: " + list, "\"" + s.backend_name + "\"",
                  near.empty() ? "add a \"backends\": {\"" + s.backend_name + "\": {...}} block"
                               : "did you mean \"" + near + "\"?"});
    }
    b->finish();
  }

  // Run.
  if (auto r = root.object("run", true)) {
    s.run.duration_s = r->number("duration_s", std::nullopt, Range::positive(), "seconds of simulated (or wall) time");
    s.run.control_period_s =
        r->number("control_period_s", 1e-3, Range{1e-6, 1.0, false}, "seconds, e.g. 0.001 for the paper's 1 ms loop");
    const double every = r->number("log_every", 1.0, Range{1.0, 1e6, false}, "write every n-th tick");
    if (every != std::floor(every))
      r->error("log_every", "not an integer", "a positive integer", std::to_string(every));
    s.run.log_every = static_cast<std::size_t>(every);
    s.run.initial_phase = r->string("initial_phase", std::nullopt);
    s.run.log_format = r->string("log_format", std::string("csv"), {"csv", "mcap"});  // docs/logs.md
    r->finish();
    if (s.run.duration_s / s.run.control_period_s > 5e7)
      r->error("duration_s", "too many ticks", "at most 5e7 ticks (duration_s / control_period_s)",
               std::to_string(s.run.duration_s / s.run.control_period_s), "shorten the run or lengthen the period");
  }

  // Estimator.
  s.estimator = read_plugin(root, "estimator", false, std::string("cop_estimator"));

  // Actuator limits (names resolved against the robot).
  for (std::size_t j = 0; j < kMaxJoints; ++j) {
    s.actuator.torque_limit_nm[j] = INFINITY;
    s.actuator.rate_limit_nmps[j] = INFINITY;
  }
  if (auto a = root.object("actuator", false)) {
    auto per_joint = [&](const char* key, std::array<double, kMaxJoints>& out) {
      auto o = a->object(key, false);
      if (!o || !o->ok()) return;
      if (!robot_ok) return;
      for (auto it = doc["actuator"][key].begin(); it != doc["actuator"][key].end(); ++it) {
        const std::size_t j = s.robot.joint_index(it.key());
        if (j == RobotModel::npos) continue;  // reported by finish() as unknown key
        out[j] = o->number(it.key(), std::nullopt, Range::positive());
      }
      for (const auto& n : s.robot.joint_names()) o->allow(n);
      o->finish();
    };
    per_joint("torque_limit_nm", s.actuator.torque_limit_nm);
    per_joint("rate_limit_nmps", s.actuator.rate_limit_nmps);
    s.actuator.safe_mode = a->string("safe_mode", "damping", {"damping", "zero_torque"}) == "damping"
                               ? SafeMode::damping
                               : SafeMode::zero_torque;
    s.actuator.safe_damping_nms = a->number("safe_damping_nms", 0.5, Range::non_negative());
    a->finish();
  }

  // Initial posture.
  if (auto in = root.object("initial", false)) {
    s.initial.pointer = in->pointer();
    s.initial.base_link =
        in->string("base_link", robot_ok && !s.robot.feet().empty() ? s.robot.links()[s.robot.feet().front().link].name
                                                                    : std::string());
    if (robot_ok && s.robot.link_index(s.initial.base_link) == RobotModel::npos)
      in->error("base_link", "unknown link", "a link of the robot", "\"" + s.initial.base_link + "\"");
    s.initial.balanced = in->boolean("balanced", false);
    s.initial.cop_m = in->number("cop_m", 0.0, Range::between(-1.0, 1.0), "static CoP of the balanced posture, m");
    if (auto q = in->object("joint_angles_rad", false)) {
      // Unknown joint names are reported only against a robot that loaded (else every key
      // would look unknown next to the robot's own error).
      if (robot_ok) {
        for (const auto& j : s.robot.joints()) {
          if (!q->has(j.name)) continue;
          Range range = Range::between(std::max(-3.2, j.angle_min_rad), std::min(3.2, j.angle_max_rad));
          const bool limited = std::isfinite(j.angle_min_rad) || std::isfinite(j.angle_max_rad);
          s.initial.joint_angles_rad[j.name] = q->number(
              j.name, 0.0, range,
              limited ? "radians; within the joint's angle_limits_rad in the robot file (" + s.robot.name() + ")"
                      : "radians (paper angles, docs/model.md 2.2)");
        }
        q->finish();
      }
    }
    in->finish();
  } else if (robot_ok && !s.robot.feet().empty()) {
    s.initial.base_link = s.robot.links()[s.robot.feet().front().link].name;
  }

  // Fall criteria.
  if (auto f = root.object("fall", false)) {
    s.fall.max_abs_phi_rad = f->number("max_abs_phi_rad", s.fall.max_abs_phi_rad, Range::positive());
    s.fall.max_unloaded_s = f->number("max_unloaded_s", s.fall.max_unloaded_s, Range::positive());
    s.fall.max_joint_speed_radps = f->number("max_joint_speed_radps", s.fall.max_joint_speed_radps, Range::positive());
    f->finish();
  }

  // Sensor model of the simulated backends (host/sensor_model.hpp).
  if (auto sn = root.object("sensors", false)) {
    SensorSpec& m = s.sensors;
    m.encoder_noise_rad = sn->number("encoder_noise_rad", 0.0, Range::between(0.0, 0.1), "sigma in rad, 0: none");
    m.encoder_quantum_rad =
        sn->number("encoder_quantum_rad", 0.0, Range::between(0.0, 0.1), "rad per count (2 pi / counts), 0: none");
    m.encoder_counts_per_rev =
        sn->number("encoder_counts_per_rev", 0.0, Range::between(0.0, 4294967296.0),
                   "counts per motor revolution (quantum 2 pi / (counts * gear_ratio)), 0: none");
    if (m.encoder_counts_per_rev > 0.0 && m.encoder_quantum_rad > 0.0)
      sn->error("encoder_counts_per_rev", "encoder_counts_per_rev and encoder_quantum_rad are both given",
                "one encoder resolution", "both",
                "counts per revolution at the motor, or a quantum in rad at the joint: keep one");
    m.cell_noise_n = sn->number("cell_noise_n", 0.0, Range::between(0.0, 1000.0), "sigma in N, 0: none");
    // The bias: one number for every cell, or {"uniform_n": b}: each cell's drawn once from U(-b, b) with the seed.
    if (const nlohmann::json* bias = sn->raw("cell_bias_n")) {
      if (bias->is_object()) {
        JsonReader br(*bias, file, sn->pointer_of("cell_bias_n"), issues);
        m.cell_bias_n = br.number("uniform_n", std::nullopt, Range::between(0.0, 1000.0),
                                  "N: each cell's bias drawn once from U(-uniform_n, +uniform_n) with the seed");
        m.cell_bias_drawn = true;
        br.finish();
      } else {
        m.cell_bias_n = sn->number("cell_bias_n", 0.0, Range::between(-1000.0, 1000.0),
                                   "N on every cell, or {\"uniform_n\": b} for a per-cell draw");
      }
    }
    m.cell_drift_n_per_s =
        sn->number("cell_drift_n_per_s", 0.0, Range::between(-1000.0, 1000.0), "N/s, from the run's start, 0: none");
    m.cell_filter_hz =
        sn->number("cell_filter_hz", 0.0, Range::between(0.0, 1e6), "the anti-alias low-pass corner in Hz, 0: none");
    // Delays in seconds: checked against the backend's physics step when the run is built.
    if (sn->has("encoder_delay_s"))
      m.encoder_delay_s = sn->number("encoder_delay_s", 0.0, Range::between(0.0, 10.0),
                                     "seconds, a multiple of the backend's physics step");
    if (sn->has("cell_delay_s"))
      m.cell_delay_s = sn->number("cell_delay_s", 0.0, Range::between(0.0, 10.0),
                                  "seconds, a multiple of the backend's physics step");
    const std::string velocity = sn->string("velocity", "engine", {"engine", "difference"});
    m.velocity = velocity == "difference" ? VelocitySource::difference : VelocitySource::engine;
    m.velocity_filter_hz = sn->number("velocity_filter_hz", 0.0, Range::between(0.0, 1e6),
                                      "the difference velocity's low-pass corner in Hz, 0: none");
    // For delay_ticks and seed the fractional part is dropped, so that a sweep's uniform draw
    // gives whole ticks and serves as a per-run seed (core/sweep draws it from (seed, run index)).
    m.delay_ticks = static_cast<std::uint64_t>(
        sn->number("delay_ticks", 0.0, Range::between(0.0, 10000.0), "control ticks (the whole part is used)"));
    m.seed = static_cast<std::uint64_t>(
        sn->number("seed", 1.0, Range::between(0.0, 9007199254740992.0), "a non-negative number"));
    sn->allow("description");
    sn->finish();
    if (m.active() && s.backend_name == "robot")
      root.error("sensors", "the robot backend has real sensors",
                 "no \"sensors\" block (or all zero) on --backend robot", "a sensor model",
                 "the sensor model is for the simulated backends; remove it or pick ode, simbody or mujoco");
  }

  // Phases (templates "base"/"mirror"/"override" expanded first).
  nlohmann::json expanded_phases;
  if (doc.contains("phases")) {
    expanded_phases = detail::expand_phase_templates(doc["phases"], file, issues);
    detail::resolve_cop_positions(expanded_phases, nullptr, nullptr, robot_ok ? &s.robot : nullptr, file, issues);
  }
  std::optional<JsonReader> ph;
  root.allow("phases");
  if (!doc.contains("phases"))
    root.error("phases", "missing required key", "an object of phases keyed by name", "nothing");
  else ph.emplace(expanded_phases, file, "/phases", issues);
  if (ph && ph->ok()) {
    const nlohmann::json& phases = expanded_phases;
    if (phases.is_object() && phases.empty()) ph->error("", "no phases", "at least one phase", "{}");
    if (phases.is_object()) {
      for (auto it = phases.begin(); it != phases.end(); ++it) {
        ph->allow(it.key());
        PhaseSpec p;
        p.name = it.key();
        JsonReader pr(it.value(), file, ph->pointer_of(it.key()), issues);
        p.pointer = pr.pointer();
        if (!pr.ok()) continue;
        pr.allow("description");
        p.terminal = pr.boolean("terminal", false);
        if (auto laws = pr.object("laws", true); laws && laws->ok()) {
          for (auto lt = it.value()["laws"].begin(); lt != it.value()["laws"].end(); ++lt) {
            laws->allow(lt.key());
            JsonReader lr(lt.value(), file, laws->pointer_of(lt.key()), issues);
            if (!lr.ok()) continue;
            LawSpec law;
            law.name = lt.key();
            law.plugin.pointer = lr.pointer();
            law.plugin.plugin = lr.string("plugin", std::nullopt);
            if (const auto* params = lr.raw("params")) {
              if (params->is_object()) law.plugin.params = *params;
              else lr.error("params", "wrong type", "an object", detail::describe_json(*params));
            }
            law.joints = lr.string_list("joints", std::nullopt);
            if (robot_ok)
              for (std::size_t k = 0; k < law.joints.size(); ++k)
                if (s.robot.joint_index(law.joints[k]) == RobotModel::npos) {
                  const std::string near = did_you_mean_hint(law.joints[k], s.robot.joint_names());
                  issues.add({file, lr.pointer_of("joints") + "/" + std::to_string(k), "unknown joint",
                              "a joint of robot \"" + s.robot.name() + "\"", "\"" + law.joints[k] + "\"", near});
                }
            if (auto refs = lr.object("references", false); refs && refs->ok()) {
              for (auto rt = lt.value()["references"].begin(); rt != lt.value()["references"].end(); ++rt) {
                refs->allow(rt.key());
                JsonReader rr(rt.value(), file, refs->pointer_of(rt.key()), issues);
                if (!rr.ok()) continue;
                ReferenceSpec ref;
                ref.channel = rt.key();
                ref.pointer = rr.pointer();
                ref.from = rr.string("from", "");
                if (rr.has("value")) ref.value = rr.number("value", 0.0);
                if (rr.has("plugin")) {
                  PluginSpec ip;
                  ip.pointer = rr.pointer();
                  ip.plugin = rr.string("plugin", std::nullopt);
                  if (const auto* params = rr.raw("params")) {
                    if (params->is_object()) ip.params = *params;
                    else rr.error("params", "wrong type", "an object", detail::describe_json(*params));
                  }
                  ref.interpolator = ip;
                } else {
                  rr.allow("params");
                }
                rr.finish();
                law.references.push_back(ref);
              }
              refs->finish();
            }
            lr.allow("description");
            lr.finish();
            p.laws.push_back(law);
          }
          laws->finish();
        }
        if (const auto* exits = pr.raw("exits")) {
          if (!exits->is_array()) {
            pr.error("exits", "wrong type", "an array of {\"to\": phase, \"when\": guard}",
                     detail::describe_json(*exits));
          } else {
            for (std::size_t i = 0; i < exits->size(); ++i) {
              JsonReader er((*exits)[i], file, pr.pointer_of("exits") + "/" + std::to_string(i), issues);
              if (!er.ok()) continue;
              ExitSpec e;
              e.pointer = er.pointer();
              e.to = er.string("to", std::nullopt);
              if (const auto* w = er.raw("when")) e.when = read_guard(*w, file, er.pointer_of("when"), issues);
              else er.error("when", "missing required key", "a guard, e.g. {\"after_s\": 5}", "nothing");
              er.allow("description");
              er.finish();
              p.exits.push_back(e);
            }
          }
        }
        if (pr.has("weld")) {
          p.weld_feet = pr.string_list("weld", std::nullopt);
          p.weld_all_loaded = false;
          if (robot_ok)
            for (std::size_t k = 0; k < p.weld_feet.size(); ++k)
              if (s.robot.foot_index(p.weld_feet[k]) == RobotModel::npos)
                issues.add({file, pr.pointer_of("weld") + "/" + std::to_string(k), "unknown foot",
                            "a foot of the robot", "\"" + p.weld_feet[k] + "\"", ""});
        }
        pr.finish();
        s.phases.push_back(std::move(p));
      }
    } else if (!phases.is_null()) {
      ph->error("", "wrong type", "an object of phases keyed by name", detail::describe_json(phases));
    }
    ph->finish();
  }
  if (const auto* success = root.raw("success"))
    s.success = read_success(*success, file, robot_ok ? &s.robot : nullptr, issues);
  root.finish();

  // Phase graph: targets exist, the initial phase exists.
  if (!s.run.initial_phase.empty() && !s.phases.empty() && !s.phase(s.run.initial_phase)) {
    std::vector<std::string> names;
    for (const auto& p : s.phases) names.push_back(p.name);
    const std::string near = did_you_mean_hint(s.run.initial_phase, names);
    issues.add({file, "/run/initial_phase", "unknown phase", "the name of a phase under /phases",
                "\"" + s.run.initial_phase + "\"", near});
  }
  // A phase without an exit is a dead end unless it is the only phase or marked terminal.
  if (s.phases.size() > 1)
    for (const auto& p : s.phases)
      if (p.exits.empty() && !p.terminal)
        issues.add({file, p.pointer + "/exits", "phase without an exit",
                    "at least one exit {\"to\": ..., \"when\": ...}", "none",
                    "add an exit, or \"terminal\": true if the phase should run until run.duration_s"});
  for (const auto& p : s.phases)
    for (const auto& e : p.exits)
      if (e.to != "end" && !s.phase(e.to)) {
        std::vector<std::string> names{"end"};
        for (const auto& q : s.phases) names.push_back(q.name);
        const std::string near = did_you_mean_hint(e.to, names);
        issues.add(
            {file, e.pointer + "/to", "unknown target phase", "a phase name or \"end\"", "\"" + e.to + "\"", near});
      }

  // Success checks name phases that exist (or "end").
  if (!s.phases.empty())
    for (const auto& c : s.success)
      if (c.kind == SuccessCheckSpec::Kind::reached && !c.name.empty() && c.name != "end" && !s.phase(c.name)) {
        std::vector<std::string> names{"end"};
        for (const auto& q : s.phases) names.push_back(q.name);
        issues.add({file, c.pointer + "/reached", "unknown phase", "the name of a phase under /phases, or \"end\"",
                    "\"" + c.name + "\"", did_you_mean_hint(c.name, names)});
      }

  // Mark issues that come from --set so the user knows where to look.
  for (const auto& a : options.set) {
    const std::string ptr = pointer_from_dotted(a.substr(0, a.find('=')));
    for (auto& i : issues.mutable_issues())
      if (i.pointer.rfind(ptr, 0) == 0 && i.file == file) i.message += " (value from --set " + a + ")";
  }
  s.robot_loaded = robot_ok;
  if (options.collect) options.collect->add_all(issues.issues());
  else issues.throw_if_any();

  s.resolved = as_written;
  s.resolved["robot"] = robot_doc;
  s.resolved["backend"] = s.backend_name;
  if (s.resolved.contains("backends") && s.resolved["backends"].is_object() &&
      !s.resolved["backends"].contains(s.backend_name) && !s.backend.plugin.empty())
    s.resolved["backends"][s.backend_name] = s.backend.params;  // the defaulted empty block, written out
  return s;
}

}  // namespace zmpctl
