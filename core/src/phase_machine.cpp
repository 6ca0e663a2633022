#include "zmpctl/host/phase_machine.hpp"

#include <algorithm>
#include <cmath>

namespace zmpctl {

namespace {

struct GuardNode {
  GuardSpec::Kind kind = GuardSpec::Kind::never;
  double value = 0.0;
  double min_height_m = 0.0;
  std::uint32_t phase = 0;  // entered
  SignalRef signal;
  std::size_t foot = 0;
  std::uint32_t law = 0, ref = 0;  // reference_done
  std::uint32_t first_child = 0, n_children = 0;
};

struct RefRuntime {
  std::uint32_t channel_id = 0;
  PluginPtr<Interpolator> interp;
  bool constant = false;
  double value = 0.0;
  bool has_signal = false;
  SignalRef signal;
};

struct LawRuntime {
  std::string name;
  PluginPtr<ControlLaw> law;
  std::vector<RefRuntime> refs;
  std::array<RefSample, kMaxReferences> samples{};
};

/// A step counts only when the swing foot really rose at least this high above the ground
/// since the phase was entered (and was unloaded, and is loaded again); a guard's own
/// min_height_m may ask for more.
constexpr double kStepClearance_m = 0.005;

struct ExitRuntime {
  std::uint32_t target = PhaseMachine::kEnd;
  std::uint32_t guard = 0;
  // The guard tests a touchdown of this foot: taking the exit completes a step, if the foot
  // really lifted and landed (an "any" with a timeout may be taken without either).
  std::size_t touchdown_foot = RobotModel::npos;
  double clearance_m = kStepClearance_m;
};

const GuardSpec* first_touchdown(const GuardSpec& g) {
  if (g.kind == GuardSpec::Kind::touchdown) return &g;
  for (const auto& c : g.children)
    if (const GuardSpec* t = first_touchdown(c)) return t;
  return nullptr;
}

struct PhaseRuntime {
  std::vector<LawRuntime> laws;
  std::vector<ExitRuntime> exits;
  ContactRequest weld;
};

}  // namespace

struct PhaseMachine::Impl {
  std::vector<PhaseRuntime> phases;
  std::vector<GuardNode> nodes;
  std::vector<std::uint32_t> children;        // indices into nodes, ranges per node
  std::vector<std::string> channels;          // global channel names (for reference())
  std::array<bool, kMaxFeet> was_unloaded{};  // touchdown armed: unloaded (and high enough) since entry
  std::size_t n_feet = 0;
  std::array<double, kMaxFeet> max_height{};  // highest sole height since entry
  std::vector<std::uint64_t> entries;         // times each phase was entered

  std::uint32_t channel(const std::string& name) {
    for (std::uint32_t i = 0; i < channels.size(); ++i)
      if (channels[i] == name) return i;
    channels.push_back(name);
    return static_cast<std::uint32_t>(channels.size() - 1);
  }

  std::uint32_t add_guard(const GuardSpec& g, const Scenario& sc, const PhaseSpec& phase, const PhaseRuntime& rt,
                          const std::string& file, IssueList& issues) {
    GuardNode node;
    node.kind = g.kind;
    node.value = g.value;
    node.min_height_m = g.min_height_m;
    const RobotModel& model = sc.robot;
    switch (g.kind) {
      case GuardSpec::Kind::above:
      case GuardSpec::Kind::below:
        if (!SignalRef::resolve(g.signal, model, node.signal)) {
          const std::string near = did_you_mean_hint(g.signal, SignalRef::all_names(model));
          issues.add({file, g.pointer + "/signal", "unknown signal",
                      "a signal such as cop, phi, theta.<joint>, foot.<foot>.force", "\"" + g.signal + "\"", near});
        }
        break;
      case GuardSpec::Kind::touchdown:
      case GuardSpec::Kind::liftoff: {
        node.foot = model.foot_index(g.signal);
        if (node.foot == RobotModel::npos) {
          const std::string near = did_you_mean_hint(g.signal, model.foot_names());
          issues.add({file, g.pointer + (g.kind == GuardSpec::Kind::touchdown ? "/touchdown" : "/liftoff"),
                      "unknown foot", "a foot of robot \"" + model.name() + "\"", "\"" + g.signal + "\"", near});
          node.foot = 0;
        }
        break;
      }
      case GuardSpec::Kind::entered: {
        bool found = false;
        for (std::uint32_t i = 0; i < sc.phases.size(); ++i)
          if (sc.phases[i].name == g.signal) {
            node.phase = i;
            found = true;
          }
        if (!found) {
          std::vector<std::string> names;
          for (const auto& q : sc.phases) names.push_back(q.name);
          const std::string near = did_you_mean_hint(g.signal, names);
          issues.add(
              {file, g.pointer + "/entered", "unknown phase", "the name of a phase", "\"" + g.signal + "\"", near});
        }
        break;
      }
      case GuardSpec::Kind::reference_done: {
        const auto dot = g.signal.find('.');
        bool found = false;
        if (dot != std::string::npos) {
          const std::string law = g.signal.substr(0, dot), ch = g.signal.substr(dot + 1);
          for (std::uint32_t l = 0; l < phase.laws.size() && !found; ++l)
            if (phase.laws[l].name == law && l < rt.laws.size())
              for (std::uint32_t r = 0; r < rt.laws[l].refs.size(); ++r)
                if (channels[rt.laws[l].refs[r].channel_id] == ch && rt.laws[l].refs[r].interp) {
                  node.law = l;
                  node.ref = r;
                  found = true;
                }
        }
        if (!found)
          issues.add({file, g.pointer + "/reference_done", "unknown reference",
                      "\"<law>.<channel>\" naming an interpolated reference of this phase", "\"" + g.signal + "\"",
                      ""});
        break;
      }
      default:
        break;
    }
    const auto index = static_cast<std::uint32_t>(nodes.size());
    nodes.push_back(node);
    if (g.kind == GuardSpec::Kind::all || g.kind == GuardSpec::Kind::any) {
      std::vector<std::uint32_t> kids;
      for (const auto& c : g.children) kids.push_back(add_guard(c, sc, phase, rt, file, issues));
      nodes[index].first_child = static_cast<std::uint32_t>(children.size());
      nodes[index].n_children = static_cast<std::uint32_t>(kids.size());
      children.insert(children.end(), kids.begin(), kids.end());
    }
    return index;
  }

  bool eval(std::uint32_t i, const State& s, double elapsed, const PhaseRuntime& phase) const noexcept {
    const GuardNode& n = nodes[i];
    switch (n.kind) {
      case GuardSpec::Kind::after:
        return elapsed >= n.value;
      case GuardSpec::Kind::above:
        return n.signal.read(s) > n.value;
      case GuardSpec::Kind::below:
        return n.signal.read(s) < n.value;
      case GuardSpec::Kind::touchdown:
        return was_unloaded[n.foot] && max_height[n.foot] >= n.min_height_m && s.feet[n.foot].loaded;
      case GuardSpec::Kind::entered:
        return static_cast<double>(entries[n.phase]) >= n.value;
      case GuardSpec::Kind::liftoff:
        return !s.feet[n.foot].loaded;
      case GuardSpec::Kind::reference_done: {
        const auto& ref = phase.laws[n.law].refs[n.ref];
        return ref.interp && ref.interp->finished(s.t_s);
      }
      case GuardSpec::Kind::all:
        for (std::uint32_t k = 0; k < n.n_children; ++k)
          if (!eval(children[n.first_child + k], s, elapsed, phase)) return false;
        return true;
      case GuardSpec::Kind::any:
        for (std::uint32_t k = 0; k < n.n_children; ++k)
          if (eval(children[n.first_child + k], s, elapsed, phase)) return true;
        return false;
      case GuardSpec::Kind::never:
        return false;
    }
    return false;
  }
};

PhaseMachine::PhaseMachine(const Scenario& sc, const PluginRegistry& registry, const SetupContext& ctx)
    : impl_(std::make_unique<Impl>()) {
  IssueList issues;
  const std::string& file = sc.file;
  const RobotModel& model = sc.robot;
  impl_->n_feet = model.feet().size();
  for (const auto& p : sc.phases) names_.push_back(p.name);
  auto phase_index = [&](const std::string& name) -> std::uint32_t {
    for (std::uint32_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return i;
    return kEnd;
  };

  impl_->phases.resize(sc.phases.size());
  impl_->entries.assign(sc.phases.size(), 0);
  for (std::size_t pi = 0; pi < sc.phases.size(); ++pi) {
    const PhaseSpec& ps = sc.phases[pi];
    PhaseRuntime& rt = impl_->phases[pi];
    std::array<bool, kMaxJoints> claimed{};
    for (const LawSpec& ls : ps.laws) {
      LawRuntime lr;
      lr.name = ls.name;
      try {
        lr.law = registry.create<ControlLaw>(ls.plugin.plugin, ls.plugin.params, file, ls.plugin.pointer);
        std::vector<std::size_t> joints;
        for (std::size_t k = 0; k < ls.joints.size(); ++k) {
          const std::size_t j = model.joint_index(ls.joints[k]);
          if (j == RobotModel::npos) continue;  // reported by the scenario loader
          if (claimed[j])
            issues.add({file, ls.plugin.pointer + "/joints/" + std::to_string(k),
                        "joint driven by two laws in one phase", "each joint driven by at most one law per phase",
                        "\"" + ls.joints[k] + "\"", "remove it from one of the laws"});
          claimed[j] = true;
          joints.push_back(j);
        }
        SetupContext lctx{ctx.model, ctx.environment, ctx.control_period_s, file, ls.plugin.pointer};
        lr.law->configure(lctx, joints);
        // References: every channel the law reads gets a runtime entry.
        const auto names = lr.law->reference_names();
        if (names.size() > kMaxReferences)
          issues.add({file, ls.plugin.pointer, "law has too many reference channels",
                      "<= " + std::to_string(kMaxReferences), std::to_string(names.size()), ""});
        std::vector<std::string> channel_names(names.begin(), names.end());
        for (const auto& r : ls.references)
          if (std::find(channel_names.begin(), channel_names.end(), r.channel) == channel_names.end()) {
            const std::string near = did_you_mean_hint(r.channel, channel_names);
            std::string list;
            for (const auto& c : channel_names) list += (list.empty() ? "" : ", ") + c;
            issues.add({file, r.pointer, "unknown reference channel",
                        list.empty() ? "none (this law reads no reference)" : "one of: " + list,
                        "\"" + r.channel + "\"", near});
          }
        for (std::size_t c = 0; c < names.size() && c < kMaxReferences; ++c) {
          RefRuntime ref;
          const std::string ch(names[c]);
          ref.channel_id = impl_->channel(ch);
          const ReferenceSpec* spec = nullptr;
          for (const auto& r : ls.references)
            if (r.channel == ch) spec = &r;
          // Start value: explicit constant, else the named signal, else the channel's own name as a
          // signal ("cop"), else for a one-joint law the joint angle ("angle").
          std::string from = spec ? spec->from : "";
          if (spec && spec->value) {
            ref.constant = true;
            ref.value = *spec->value;
          } else {
            if (from.empty()) {
              SignalRef probe;
              if (SignalRef::resolve(ch, model, probe)) from = ch;
              else if (joints.size() == 1) from = "theta." + model.joints()[joints[0]].name;
            }
            if (!from.empty() && SignalRef::resolve(from, model, ref.signal)) ref.has_signal = true;
            else if (!from.empty()) {
              const std::string near = did_you_mean_hint(from, SignalRef::all_names(model));
              issues.add({file, spec ? spec->pointer + "/from" : ls.plugin.pointer, "unknown signal",
                          "a signal such as cop or theta.<joint>", "\"" + from + "\"", near});
            } else {
              ref.constant = true;  // no signal: starts at 0
            }
          }
          if (spec && spec->interpolator) {
            try {
              ref.interp = registry.create<Interpolator>(spec->interpolator->plugin, spec->interpolator->params, file,
                                                         spec->interpolator->pointer);
              SetupContext ictx{ctx.model, ctx.environment, ctx.control_period_s, file, spec->interpolator->pointer};
              ref.interp->configure(ictx);
            } catch (const ConfigError& e) {
              issues.add_all(e.issues());
            } catch (const std::exception& e) {
              issues.add({file, spec->interpolator->pointer, e.what(), "", "", ""});
            }
          }
          lr.refs.push_back(std::move(ref));
        }
      } catch (const ConfigError& e) {
        issues.add_all(e.issues());
      } catch (const std::exception& e) {
        issues.add({file, ls.plugin.pointer, e.what(), "", "", "fix the plugin or its parameters"});
      }
      rt.laws.push_back(std::move(lr));
    }
    for (const ExitSpec& es : ps.exits) {
      ExitRuntime ex;
      ex.target = es.to == "end" ? kEnd : phase_index(es.to);
      ex.guard = impl_->add_guard(es.when, sc, ps, rt, file, issues);
      if (const GuardSpec* t = first_touchdown(es.when)) {
        ex.touchdown_foot = model.foot_index(t->signal);
        ex.clearance_m = std::max(kStepClearance_m, t->min_height_m);
      }
      rt.exits.push_back(ex);
    }
    for (std::size_t f = 0; f < model.feet().size(); ++f) rt.weld.weld[f] = ps.weld_all_loaded;
    for (const auto& name : ps.weld_feet) {
      const std::size_t f = model.foot_index(name);
      if (f != RobotModel::npos) rt.weld.weld[f] = true;
    }
  }

  // Graph checks: every phase reachable from the initial one; a phase without an exit is
  // allowed only as the last one (it runs until run.duration_s).
  const std::uint32_t initial = phase_index(sc.run.initial_phase);
  initial_ = initial == kEnd ? 0 : initial;
  std::vector<bool> reached(names_.size(), false);
  std::vector<std::uint32_t> stack;
  if (initial != kEnd) {
    stack.push_back(initial);
    reached[initial] = true;
  }
  while (!stack.empty()) {
    const std::uint32_t p = stack.back();
    stack.pop_back();
    for (const auto& e : impl_->phases[p].exits)
      if (e.target != kEnd && !reached[e.target]) {
        reached[e.target] = true;
        stack.push_back(e.target);
      }
  }
  for (std::size_t p = 0; p < names_.size(); ++p)
    if (initial != kEnd && !reached[p])
      issues.add({file, sc.phases[p].pointer, "unreachable phase",
                  "a phase reachable from run.initial_phase \"" + sc.run.initial_phase + "\"",
                  "no exit leads to \"" + names_[p] + "\"",
                  "add an exit with \"to\": \"" + names_[p] + "\" or remove the phase"});
  issues.throw_if_any();
}

PhaseMachine::~PhaseMachine() = default;

const std::string& PhaseMachine::phase_name(std::uint32_t index) const {
  static const std::string end = "end";
  return index < names_.size() ? names_[index] : end;
}

std::uint64_t PhaseMachine::entries(std::uint32_t phase) const noexcept {
  return phase < impl_->entries.size() ? impl_->entries[phase] : 0;
}

std::uint32_t PhaseMachine::channel_id(const std::string& channel) const { return impl_->channel(channel); }

double PhaseMachine::reference(std::uint32_t channel) const noexcept {
  if (current_ == kEnd) return NAN;
  for (const auto& law : impl_->phases[current_].laws)
    for (std::size_t r = 0; r < law.refs.size(); ++r)
      if (law.refs[r].channel_id == channel) return law.samples[r].value;
  return NAN;
}

void PhaseMachine::start(const State& state) noexcept {
  history_size_ = 0;
  steps_ = 0;
  std::fill(impl_->entries.begin(), impl_->entries.end(), 0);
  // The scenario loader guarantees the initial phase exists; index 0 if names_ is in file order.
  enter(initial_, state, JointTorques{});
}

void PhaseMachine::enter(std::uint32_t phase, const State& state, const JointTorques& previous) noexcept {
  current_ = phase;
  entered_s_ = state.t_s;
  if (history_size_ < kMaxHistory) history_[history_size_++] = {state.t_s, phase};
  else ++history_dropped_;
  if (phase == kEnd) return;
  ++impl_->entries[phase];
  for (std::size_t f = 0; f < impl_->n_feet; ++f) {
    impl_->was_unloaded[f] = !state.feet[f].loaded;
    impl_->max_height[f] = state.feet[f].height_m;
  }
  for (auto& law : impl_->phases[phase].laws) {
    for (std::size_t r = 0; r < law.refs.size(); ++r) {
      auto& ref = law.refs[r];
      const double y0 = ref.constant ? ref.value : (ref.has_signal ? ref.signal.read(state) : 0.0);
      if (ref.interp) {
        ref.interp->start(state.t_s, y0);
        law.samples[r] = ref.interp->sample(state.t_s);
      } else {
        law.samples[r] = {y0, 0.0};
      }
    }
    law.law->start(state, previous);
  }
}

Status PhaseMachine::step(const State& state, const JointTorques& previous, JointTorques& out,
                          ContactRequest& contacts) noexcept {
  out = JointTorques{};
  if (current_ == kEnd) return Status::ok;
  for (std::size_t f = 0; f < impl_->n_feet; ++f) {
    if (!state.feet[f].loaded) impl_->was_unloaded[f] = true;
    impl_->max_height[f] = std::max(impl_->max_height[f], state.feet[f].height_m);
  }
  // Exits: the first guard that holds wins; at most one transition per tick.
  const PhaseRuntime* phase = &impl_->phases[current_];
  const double elapsed = state.t_s - entered_s_;
  for (const auto& e : phase->exits)
    if (impl_->eval(e.guard, state, elapsed, *phase)) {
      if (const std::size_t f = e.touchdown_foot; f != RobotModel::npos && impl_->was_unloaded[f] &&
                                                  impl_->max_height[f] >= e.clearance_m && state.feet[f].loaded)
        ++steps_;
      enter(e.target, state, previous);
      if (current_ == kEnd) return Status::ok;
      phase = &impl_->phases[current_];
      break;
    }
  contacts = phase->weld;
  Status worst = Status::ok;
  for (auto& law : impl_->phases[current_].laws) {
    for (std::size_t r = 0; r < law.refs.size(); ++r)
      if (law.refs[r].interp) law.samples[r] = law.refs[r].interp->sample(state.t_s);
    const Status s = law.law->update(state, std::span<const RefSample>(law.samples.data(), law.refs.size()), out);
    if (s != Status::ok && worst == Status::ok) worst = s;
  }
  return worst;
}

}  // namespace zmpctl
