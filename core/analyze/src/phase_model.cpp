// Phase model: which feet are held, which joints are locked, where the phase starts, and the
// law models with their parameters read exactly as the plugins read them (defaults included).
#include "phase_model.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <span>

#include "zmpctl/host/posture.hpp"

namespace zmpctl::analyze {

namespace {

double num(const nlohmann::json& params, const char* key, double fallback) {
  return params.contains(key) && params.at(key).is_number() ? params.at(key).get<double>() : fallback;
}
std::string str(const nlohmann::json& params, const char* key) {
  return params.contains(key) && params.at(key).is_string() ? params.at(key).get<std::string>() : std::string();
}

/// A guard (or one inside all/any) of the form {signal: "cop", above/below: x}.
bool cop_threshold(const GuardSpec& g, double& x) {
  if ((g.kind == GuardSpec::Kind::above || g.kind == GuardSpec::Kind::below) && g.signal == "cop") {
    x = g.value;
    return true;
  }
  for (const auto& c : g.children)
    if (cop_threshold(c, x)) return true;
  return false;
}

std::string guard_kind(const GuardSpec& g) {
  switch (g.kind) {
    case GuardSpec::Kind::after:
      return "after_s";
    case GuardSpec::Kind::above:
      return "signal above";
    case GuardSpec::Kind::below:
      return "signal below";
    case GuardSpec::Kind::touchdown:
      return "touchdown";
    case GuardSpec::Kind::liftoff:
      return "liftoff";
    case GuardSpec::Kind::reference_done:
      return "reference_done";
    case GuardSpec::Kind::entered:
      return "entered";
    case GuardSpec::Kind::all:
      return g.children.empty() ? "all" : guard_kind(g.children.front());
    case GuardSpec::Kind::any:
      return g.children.empty() ? "any" : guard_kind(g.children.front());
    default:
      return "never";
  }
}

bool moving_reference(const LawSpec& law) {
  for (const auto& r : law.references)
    if (r.interpolator && r.interpolator->plugin != "hold") return true;
  return false;
}

}  // namespace

double RefChannel::sample(double t_s) const {
  if (!interpolator) return start;
  return interpolator->sample(t_s).value;
}

Eigen::VectorXd initial_posture(const Scenario& s, std::size_t& base_link) {
  const RobotModel& model = s.robot;
  std::array<double, kMaxJoints> th{};
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    auto it = s.initial.joint_angles_rad.find(model.joints()[j].name);
    th[j] = it == s.initial.joint_angles_rad.end() ? 0.0 : it->second;
  }
  base_link = model.link_index(s.initial.base_link);
  if (base_link == RobotModel::npos) base_link = model.root_link();
  if (s.initial.balanced) th = balanced_posture(model, s.environment, base_link, th, s.initial.cop_m).theta_rad;
  Eigen::VectorXd out(static_cast<Eigen::Index>(model.joints().size()));
  for (std::size_t j = 0; j < model.joints().size(); ++j) out[static_cast<Eigen::Index>(j)] = th[j];
  return out;
}

PhaseModel build_phase(const Scenario& s, const PhaseSpec& phase, const PluginRegistry& registry,
                       bool free_tracking_joints, const Eigen::VectorXd* entry_from_run,
                       const std::string& entry_source) {
  PhaseModel pm;
  pm.phase = phase.name;
  const RobotModel& model = s.robot;
  const std::size_t npos = RobotModel::npos;
  auto fail = [&](std::string why) {
    pm.ok = false;
    pm.reason = std::move(why);
    return std::move(pm);
  };
  if (phase.laws.empty()) return fail("the phase has no law");

  // 1. Laws: which are balance laws, which track moving references (their joints are locked).
  std::vector<std::size_t> locked;
  std::vector<bool> driven(model.joints().size(), false);
  std::size_t stance_foot = npos;
  bool weight_shift = false;
  std::vector<const LawSpec*> modelled;
  std::string unmodelled;  // reported after the entry check (a hold's touchdown entry is the first reason)
  for (const LawSpec& law : phase.laws) {
    std::vector<std::size_t> joints;
    for (const auto& name : law.joints) joints.push_back(model.joint_index(name));
    for (std::size_t j : joints)
      if (j != npos) driven[j] = true;
    const std::string& plugin = law.plugin.plugin;
    if (plugin == "cop_balance") {
      for (std::size_t f = 0; f < model.feet().size(); ++f)
        if (!joints.empty() && model.feet()[f].ankle_joint == joints[0]) stance_foot = f;
      modelled.push_back(&law);
    } else if (plugin == "cop_weight_shift") {
      weight_shift = true;
      modelled.push_back(&law);
    } else if (plugin == "landed_load") {
      modelled.push_back(&law);  // both feet held: the closed chain of the hold after touchdown
    } else if (plugin == "joint_pd" || plugin == "joint_position") {
      if (moving_reference(law) && !free_tracking_joints) {
        for (std::size_t j : joints) locked.push_back(j);
        pm.assumptions.push_back("law \"" + law.name + "\" (" + plugin +
                                 ") tracks a moving reference: its joint is held at the entry angle");
      } else {
        if (moving_reference(law)) {
          ++pm.tracking_freed;
          pm.assumptions.push_back("law \"" + law.name + "\" (" + plugin +
                                   ") tracks a moving reference: linearised as its PD about the operating point, the "
                                   "reference's rate an input (it does not change stability)");
        }
        if (plugin == "joint_pd" && law.plugin.params.contains("gravity_compensation") &&
            law.plugin.params.at("gravity_compensation").value("enabled", false))
          return fail("law \"" + law.name + "\" (joint_pd) compensates gravity: not modelled");
        modelled.push_back(&law);
      }
    } else if (unmodelled.empty()) {
      unmodelled = "law \"" + law.name + "\": no linear model of plugin \"" + plugin + "\"";
    }
  }
  bool has_balance = weight_shift || stance_foot != npos;
  if (!has_balance && !locked.empty() && modelled.empty())
    return fail(
        "every law tracks a moving reference (position control along a trajectory): the phase has no rest point");

  // 2. Entry posture.
  std::size_t init_base = 0;
  const Eigen::VectorXd theta_init = initial_posture(s, init_base);
  pm.initial_phase = phase.name == s.run.initial_phase;
  Eigen::VectorXd entry = theta_init;
  if (!pm.initial_phase) {
    bool found = false;
    std::string blocking;
    for (const PhaseSpec& other : s.phases)
      for (const ExitSpec& e : other.exits) {
        if (e.to != phase.name) continue;
        double x = 0.0;
        if (!found && cop_threshold(e.when, x)) {
          std::array<double, kMaxJoints> guess{};
          for (Eigen::Index j = 0; j < theta_init.size(); ++j) guess[static_cast<std::size_t>(j)] = theta_init[j];
          const PostureResult p = balanced_posture(model, s.environment, init_base, guess, x);
          if (p.converged) {
            for (Eigen::Index j = 0; j < entry.size(); ++j) entry[j] = p.theta_rad[static_cast<std::size_t>(j)];
            found = true;
            pm.assumptions.push_back("entry posture: feet flat, at rest, static CoP at " + std::to_string(x * 1e3) +
                                     " mm (the exit threshold of phase \"" + other.name + "\")");
          }
        } else if (blocking.empty()) {
          blocking = "entered from phase \"" + other.name + "\" on " + guard_kind(e.when);
        }
      }
    if (!found && entry_from_run && entry_from_run->size() == entry.size()) {
      entry = *entry_from_run;
      found = true;
      pm.assumptions.push_back("entry posture: " + entry_source);
    }
    if (!found) {
      if (weight_shift) {
        pm.assumptions.push_back(
            "entry posture: the initial posture (the weight shift's equilibrium does not depend on it)");
      } else {
        return fail((blocking.empty() ? std::string("no phase leads here") : blocking) +
                    ": the operating point is the posture the previous phase's motion ends in, known only from a run");
      }
    }
  }
  pm.theta_entry = entry;
  if (!unmodelled.empty()) return fail(unmodelled);

  // 3. Contacts.
  Contacts c;
  auto foot_of_link = [&](std::size_t link) {
    for (std::size_t f = 0; f < model.feet().size(); ++f)
      if (model.feet()[f].link == link) return f;
    return npos;
  };
  if (model.feet().empty()) return fail("the robot has no foot");
  if (weight_shift || stance_foot == npos) {
    std::size_t base_foot = foot_of_link(init_base);
    if (base_foot == npos) base_foot = 0;
    c.base_link = model.feet()[base_foot].link;
    for (std::size_t f = 0; f < model.feet().size(); ++f)
      if (f != base_foot) c.held_links.push_back(model.feet()[f].link);
    pm.base_foot = model.feet()[base_foot].name;
  } else {
    c.base_link = model.feet()[stance_foot].link;
    pm.base_foot = model.feet()[stance_foot].name;
    if (model.feet().size() > 1)
      pm.assumptions.push_back("single support on \"" + pm.base_foot + "\": the other feet are in the air");
  }
  pm.held_feet.push_back(pm.base_foot);
  for (std::size_t link : c.held_links) pm.held_feet.push_back(model.feet()[foot_of_link(link)].name);
  pm.assumptions.push_back(std::string("feet in contact are held flat (no rolling or slipping); contact mode ") +
                           to_string(s.environment.contact));
  for (std::size_t j = 0; j < model.joints().size(); ++j)
    if (!driven[j] && std::find(locked.begin(), locked.end(), j) == locked.end()) {
      // A joint no law drives: with both feet held it moves with the chain; otherwise it
      // would dangle a free link (e.g. a swing foot), which is no part of the balance loop.
      if (c.held_links.empty()) {
        locked.push_back(j);
        pm.assumptions.push_back("joint \"" + model.joints()[j].name +
                                 "\" is driven by no law: held at its entry angle");
      }
    }
  c.locked_joints = locked;
  c.theta_lock = entry;
  for (std::size_t j : locked) pm.locked.push_back(model.joints()[j].name);

  // 4. Estimator.
  EstimatorModel est;
  const nlohmann::json& ep = s.estimator.params;
  if (ep.contains("sway")) {
    for (const auto& n : ep.at("sway").value("plus", nlohmann::json::array()))
      est.plus.push_back(model.joint_index(n.get<std::string>()));
    for (const auto& n : ep.at("sway").value("minus", nlohmann::json::array()))
      est.minus.push_back(model.joint_index(n.get<std::string>()));
  }
  if (est.plus.empty() && est.minus.empty()) {
    for (const Foot& f : model.feet()) {
      if (f.side == Side::left) est.minus.push_back(f.ankle_joint);
      else if (est.plus.empty()) est.plus.push_back(f.ankle_joint);
    }
  }
  for (std::size_t j : est.plus)
    if (j == npos) return fail("estimator sway joint not in the model");
  for (std::size_t j : est.minus)
    if (j == npos) return fail("estimator sway joint not in the model");
  est.feet = model.feet().size();
  est.cell_foot.assign(model.load_cells().size(), npos);
  for (std::size_t i = 0; i < model.load_cells().size(); ++i) {
    est.cell_x.push_back(model.load_cells()[i].position_m.x);
    for (std::size_t f = 0; f < model.feet().size(); ++f)
      if (model.feet()[f].link == model.load_cells()[i].link) est.cell_foot[i] = f;
  }
  est.velocity_filter_hz = num(ep, "velocity_filter_hz", 0.0);
  if (est.velocity_filter_hz > 0.0)
    pm.assumptions.push_back("the estimator's velocity low-pass (" + std::to_string(est.velocity_filter_hz) +
                             " Hz) is not modelled");

  // 5. Law models, references.
  std::vector<std::unique_ptr<LawModel>> laws;
  for (const LawSpec* law : modelled) {
    const nlohmann::json& p = law->plugin.params;
    std::vector<std::size_t> joints;
    for (const auto& name : law->joints) joints.push_back(model.joint_index(name));
    const std::string& plugin = law->plugin.plugin;
    if (plugin == "cop_balance") {
      CopBalanceParams cp;
      cp.joint = joints.at(0);
      const Foot& foot = model.feet()[stance_foot];
      const std::string toe = str(p, "toe_cell"), heel = str(p, "heel_cell");
      cp.toe = toe.empty() ? foot.inner_cell : model.cell_index(toe);
      cp.heel = heel.empty() ? foot.outer_cell : model.cell_index(heel);
      if (cp.toe == npos || cp.heel == npos) return fail("law \"" + law->name + "\": unknown load cell");
      cp.kd = num(p, "kd", 30.0);
      cp.kp = num(p, "kp", 500.0);
      cp.kf = num(p, "kf", 1.0);
      const Vec2 th = model.load_cells()[cp.toe].position_m - model.load_cells()[cp.heel].position_m;
      pm.half_length_m = 0.5 * std::sqrt(dot(th, th));
      pm.balance_joint = cp.joint;
      laws.push_back(make_cop_balance(cp));
    } else if (plugin == "cop_weight_shift") {
      if (joints.size() != 4) return fail("law \"" + law->name + "\": cop_weight_shift drives four joints");
      WeightShiftParams wp;
      for (std::size_t k = 0; k < 4; ++k) wp.joints[k] = joints[k];
      auto anchor = [&](std::size_t k) { return model.joints()[wp.joints[k]].anchor_m; };
      if (anchor(0).x > anchor(3).x) {  // mirrored listing, as the plugin restores it
        std::swap(wp.joints[0], wp.joints[3]);
        std::swap(wp.joints[1], wp.joints[2]);
      }
      auto norm = [](Vec2 v) { return std::sqrt(dot(v, v)); };
      wp.half_body_m = 0.5 * norm(anchor(2) - anchor(1));
      wp.leg_m = 0.5 * (norm(anchor(1) - anchor(0)) + norm(anchor(2) - anchor(3)));
      wp.half_stance_m = 0.5 * norm(anchor(3) - anchor(0));
      wp.kd = num(p, "kd", 5.0);
      wp.kp = num(p, "kp", 10.0);
      wp.kf = num(p, "kf", 100.0);
      wp.hip_weighted = str(p, "distribution") != "pseudo_inverse";
      wp.w_min = num(p, "w_min", 0.02);
      if (num(p, "null_space_blend_s", 0.0) > 0.0)
        pm.assumptions.push_back("law \"" + law->name +
                                 "\": the null-space blend decays after entry and moves nothing: not modelled");
      laws.push_back(make_weight_shift(wp));
      // Reference "cop".
      RefChannel rc;
      rc.law = law->name;
      rc.channel = "cop";
      const ReferenceSpec* spec = nullptr;
      for (const auto& r : law->references)
        if (r.channel == "cop") spec = &r;
      // Start value: a constant, or the signal at entry; at rest every CoP signal equals the
      // static CoP of the entry posture.
      {
        std::array<double, kMaxJoints> th{};
        for (Eigen::Index j = 0; j < entry.size(); ++j) th[static_cast<std::size_t>(j)] = entry[j];
        rc.start =
            static_cop(model, s.environment, std::span<const double>(th.data(), model.joints().size()), init_base);
      }
      if (spec && spec->value) rc.start = *spec->value;
      rc.end = rc.start;
      if (spec && spec->interpolator) {
        auto ip = registry.create<Interpolator>(spec->interpolator->plugin, spec->interpolator->params, s.file,
                                                spec->interpolator->pointer);
        const SetupContext ctx{model, s.environment, s.run.control_period_s, s.file, spec->interpolator->pointer};
        ip->configure(ctx);
        ip->start(0.0, rc.start);
        rc.end = ip->sample(1e7).value;
        rc.interpolator = std::shared_ptr<Interpolator>(ip.release(), ip.get_deleter());
      }
      pm.refs.push_back(rc);
    } else if (plugin == "landed_load") {
      LandedLoadParams lp;
      lp.joint = joints.at(0);
      std::size_t stance = npos;
      for (std::size_t f = 0; f < model.feet().size(); ++f)
        if (model.feet()[f].ankle_joint == lp.joint) stance = f;
      if (stance == npos) return fail("law \"" + law->name + "\": its joint attaches no foot");
      const std::string landed = str(p, "landed_foot");
      lp.landed_foot = landed.empty() ? (model.feet().size() == 2 ? 1 - stance : npos) : model.foot_index(landed);
      if (lp.landed_foot == npos || lp.landed_foot == stance) return fail("law \"" + law->name + "\": no landed foot");
      const Foot& sf = model.feet()[stance];
      const std::string toe = str(p, "toe_cell"), heel = str(p, "heel_cell");
      const std::size_t ti = toe.empty() ? sf.inner_cell : model.cell_index(toe);
      const std::size_t hi = heel.empty() ? sf.outer_cell : model.cell_index(heel);
      if (ti == npos || hi == npos) return fail("law \"" + law->name + "\": unknown load cell");
      // s as the plugin computes it (reference pose: cell positions are world positions there).
      const auto& cells = model.load_cells();
      const Foot& lf = model.feet()[lp.landed_foot];
      const double x_landed = 0.5 * (cells[lf.inner_cell].position_m.x + cells[lf.outer_cell].position_m.x);
      const double x_mid = 0.5 * (cells[ti].position_m.x + cells[hi].position_m.x);
      lp.side = (x_landed - x_mid) * (cells[ti].position_m.x - cells[hi].position_m.x) >= 0.0 ? 1.0 : -1.0;
      lp.kd = num(p, "kd", 30.0);
      lp.kp = num(p, "kp", 500.0);
      lp.ki = num(p, "ki", 1.0);
      lp.target_n = num(p, "target_n", 2.0);
      laws.push_back(make_landed_load(lp));
    } else {
      JointPdParams jp;
      jp.joint = joints.at(0);
      jp.kp = num(p, "kp", plugin == "joint_position" ? 500.0 : 0.0);
      jp.kd = num(p, "kd", plugin == "joint_position" ? 30.0 : 0.0);
      if (p.value("bumpless", false))
        pm.assumptions.push_back(
            "law \"" + law->name +
            "\": its bumpless bias is a constant at rest: it moves the operating point, not the dynamics");
      laws.push_back(make_joint_pd(jp));
    }
    pm.law_names.push_back(law->name);
    pm.law_plugins.push_back(plugin);
    if (pm.primary == static_cast<std::size_t>(-1) && (plugin == "cop_balance" || plugin == "cop_weight_shift"))
      pm.primary = pm.law_names.size() - 1;
  }
  if (pm.primary == static_cast<std::size_t>(-1)) pm.primary = 0;

  PlanarDynamics dyn(model, s.environment, c);
  pm.loop = std::make_unique<ClosedLoop>(std::move(dyn), std::move(est), std::move(laws), entry);
  if (pm.loop->dof() == 0) return fail("no degree of freedom is left (every joint held or the chain closed)");
  pm.ok = true;
  return pm;
}

}  // namespace zmpctl::analyze
