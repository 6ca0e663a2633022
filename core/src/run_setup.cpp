// Building a run from a Scenario (host/run_setup.hpp).
#include "zmpctl/host/run_setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "run_budget.hpp"
#include "zmpctl/host/posture.hpp"

namespace zmpctl {

std::vector<std::string> LogSchema::names(const RobotModel& model) {
  std::vector<std::string> cols = {"t", "phase", "support", "cop", "cop_ref", "phi", "com_x", "force_total"};
  for (const auto& j : model.joints()) cols.push_back("q." + j.name);
  for (const auto& j : model.joints()) cols.push_back("qd." + j.name);
  for (const auto& j : model.joints()) cols.push_back("tau." + j.name);
  for (const auto& c : model.load_cells()) cols.push_back("f." + c.name);
  return cols;
}

std::vector<std::string> LogSchema::frame_names(const RobotModel& model) {
  std::vector<std::string> cols = {"tick", "t_frame", "sequence", "flags"};
  for (const auto& j : model.joints()) cols.push_back("theta." + j.name);
  for (const auto& j : model.joints()) cols.push_back("theta_dot." + j.name);
  for (const auto& c : model.load_cells()) cols.push_back("f." + c.name);
  cols.push_back("mode_cmd");
  for (const auto& j : model.joints()) cols.push_back("tau_cmd." + j.name);
  cols.push_back("mode");
  for (const auto& j : model.joints()) cols.push_back("tau." + j.name);
  return cols;
}

std::vector<std::string> LogSchema::support_labels() { return {"none", "double", "left", "right", "single"}; }

namespace {

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

void check_honoured(const Scenario& sc, const BackendInfo& info, IssueList& issues) {
  const Environment& env = sc.environment;
  const Environment def;
  const std::string who = "backend \"" + sc.backend.plugin + "\" (" + info.engine + ")";
  auto need = [&](bool set, const char* key, std::string found) {
    if (set && !contains(info.honoured, key))
      issues.add({sc.file, std::string("/environment/") + key, who + " cannot honour this setting",
                  "the default (or a backend that honours " + std::string(key) + ")", std::move(found),
                  "remove environment." + std::string(key) +
                      " or pick another backend with --backend; `zmpctl "
                      "plugins` lists what each backend honours"});
  };
  const bool force = env.external_force_n.x != 0.0 || env.external_force_n.y != 0.0;
  need(env.slope_rad != def.slope_rad, "slope_rad", std::to_string(env.slope_rad));
  need(env.gravity_mps2 != def.gravity_mps2, "gravity_mps2", std::to_string(env.gravity_mps2));
  need(force, "external_force_n",
       "[" + std::to_string(env.external_force_n.x) + ", " + std::to_string(env.external_force_n.y) + "]");
  need(env.external_force_link != def.external_force_link && force, "external_force_link", env.external_force_link);
  need(env.friction != def.friction, "friction", std::to_string(env.friction));
  const std::string mode = to_string(env.contact);
  if (!contains(info.capabilities, mode))
    issues.add({sc.file, "/environment/contact", who + " does not support this contact mode", "one of its capabilities",
                mode, "use another environment.contact or another backend"});
}

std::size_t physics_substeps(double control_period_s, double physics_step_s) noexcept {
  const double ratio = control_period_s / physics_step_s;
  if (!(physics_step_s > 0.0) || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1.0)
    return 0;
  return static_cast<std::size_t>(std::round(ratio));
}

InitialState initial_posture(const Scenario& scenario, IssueList& issues) {
  const RobotModel& model = scenario.robot;
  InitialState initial{};
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    auto it = scenario.initial.joint_angles_rad.find(model.joints()[j].name);
    initial.theta_rad[j] = it == scenario.initial.joint_angles_rad.end() ? 0.0 : it->second;
  }
  initial.base_link = model.link_index(scenario.initial.base_link);
  if (initial.base_link == RobotModel::npos) initial.base_link = model.root_link();
  if (scenario.initial.balanced) {
    const PostureResult p =
        balanced_posture(model, scenario.environment, initial.base_link, initial.theta_rad, scenario.initial.cop_m);
    if (!p.converged)
      issues.add(
          {scenario.file, "/initial/balanced", "no balanced posture found near the given joint angles",
           "a posture with every foot flat and the static CoP at " + std::to_string(scenario.initial.cop_m) + " m",
           "residual " + std::to_string(p.residual), "give initial.joint_angles_rad closer to a standing posture"});
    initial.theta_rad = p.theta_rad;
  }
  return initial;
}

namespace {

/// The backend, loaded; the physics step and the sub-steps per control period.
void build_backend(const Scenario& sc, const PluginRegistry& registry, RunPlugins& run, IssueList& issues) {
  const std::string& file = sc.file;
  try {
    // The block /backends/<name> is the parameter object itself (no "params" level).
    run.backend =
        registry.create_at<Backend>(sc.backend.plugin, sc.backend.params, file, sc.backend.pointer, sc.backend.pointer);
    run.used.push_back(registry.find("backend", sc.backend.plugin, file, sc.backend.pointer));
    run.backend->load(sc.robot, sc.environment);
    check_honoured(sc, run.backend->describe(), issues);
    run.physics_step_s = run.backend->physics_step_s();
    if (run.backend->realtime()) return;  // hardware: the control period is the loop period
    const double dt = run.physics_step_s;
    run.substeps = physics_substeps(sc.run.control_period_s, dt);
    if (run.substeps == 0) {
      issues.add({file, "/run/control_period_s", "control period is not an integer multiple of the physics step",
                  "a multiple of " + std::to_string(dt) + " s (backend \"" + sc.backend.plugin + "\")",
                  std::to_string(sc.run.control_period_s) + " s",
                  "change run.control_period_s or " + sc.backend.pointer + "/physics_step_s"});
      run.substeps = 1;
    }
    detail::check_run_budget(sc, dt, run.substeps, issues);
  } catch (const ConfigError& e) {
    issues.add_all(e.issues());
  } catch (const std::exception& e) {
    issues.add({file, sc.backend.pointer, std::string("backend failed to load: ") + e.what(), "", "", ""});
  }
}

}  // namespace

RunPlugins build_plugins(const Scenario& sc, const PluginRegistry& registry, IssueList& issues,
                         PluginPtr<Backend> backend) {
  RunPlugins run;
  const std::string& file = sc.file;
  const SetupContext ctx{sc.robot, sc.environment, sc.run.control_period_s, file, ""};
  if (backend) {
    try {
      backend->load(sc.robot, sc.environment);
      run.physics_step_s = backend->physics_step_s();
    } catch (const std::exception& e) {
      issues.add({file, sc.backend.pointer, std::string("backend failed to load: ") + e.what(), "", "", ""});
    }
    run.backend = std::move(backend);
  } else {
    build_backend(sc, registry, run, issues);
  }

  try {
    run.estimator =
        registry.create<StateEstimator>(sc.estimator.plugin, sc.estimator.params, file, sc.estimator.pointer);
    run.used.push_back(registry.find("estimator", sc.estimator.plugin, file, sc.estimator.pointer));
    SetupContext ectx = ctx;
    ectx.pointer = sc.estimator.pointer;
    run.estimator->configure(ectx);
  } catch (const ConfigError& e) {
    issues.add_all(e.issues());
  } catch (const std::exception& e) {
    issues.add({file, sc.estimator.pointer, e.what(), "", "", ""});
  }

  try {
    run.phases = std::make_unique<PhaseMachine>(sc, registry, ctx);
    for (const auto& p : sc.phases)
      for (const auto& l : p.laws) {
        bool seen = false;
        for (const auto& u : run.used) seen = seen || u.name == l.plugin.plugin;
        if (!seen) run.used.push_back(registry.find("law", l.plugin.plugin, file, l.plugin.pointer));
      }
  } catch (const ConfigError& e) {
    issues.add_all(e.issues());
  } catch (const std::exception& e) {
    issues.add({file, "/phases", e.what(), "", "", ""});
  }
  return run;
}

}  // namespace zmpctl
