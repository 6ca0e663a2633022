// PluginSetup and the checks the plugin bases make once at configure (law.hpp,
// estimator.hpp, interpolator.hpp).
#include "zmpctl/setup.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "zmpctl/error.hpp"
#include "zmpctl/estimator.hpp"
#include "zmpctl/law.hpp"

namespace zmpctl {

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

void PluginSetup::bind(const SetupContext& ctx, const char* plugin) {
  plugin_ = plugin ? plugin : "";
  file_ = ctx.file;
  pointer_ = ctx.pointer;
  if (!(ctx.control_period_s > 0.0) || !std::isfinite(ctx.control_period_s))
    fail(pointer_, "bad control period", "> 0 s", number_text(ctx.control_period_s));
  model_.emplace(ctx.model);
  environment_ = ctx.environment;
  control_period_s_ = ctx.control_period_s;
}

void PluginSetup::fail(const std::string& at, std::string message, std::string expected, std::string found,
                       std::string hint) const {
  throw ConfigError(ConfigIssue{file_, at, std::move(message), std::move(expected), std::move(found), std::move(hint)});
}

namespace {

/// The index @p index of @p name, or a ConfigError with the candidates and a did-you-mean.
std::size_t found_or_fail(const PluginSetup& s, std::size_t index, const std::string& name, const std::string& at,
                          const char* what, const std::vector<std::string>& candidates, const std::string& expected) {
  if (index != RobotModel::npos) return index;
  s.fail(at, std::string("unknown ") + what, expected, quoted(name), did_you_mean_hint(name, candidates));
}

std::string one_of(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return "one of: " + list;
}

}  // namespace

std::size_t PluginSetup::joint(const std::string& name, const std::string& at) const {
  return found_or_fail(*this, model_->joint_index(name), name, at, "joint", model_->joint_names(),
                       "a joint of the model");
}

std::size_t PluginSetup::cell(const std::string& name, const std::string& at) const {
  return found_or_fail(*this, model_->cell_index(name), name, at, "load cell", model_->cell_names(),
                       "a load cell of the model");
}

std::size_t PluginSetup::foot(const std::string& name, const std::string& at) const {
  return found_or_fail(*this, model_->foot_index(name), name, at, "foot", model_->foot_names(), "a foot of the model");
}

std::size_t PluginSetup::link(const std::string& name, const std::string& at) const {
  const auto names = model_->link_names();
  return found_or_fail(*this, model_->link_index(name), name, at, "link", names, one_of(names));
}

std::size_t PluginSetup::foot_of_ankle(std::size_t joint) const noexcept {
  std::size_t foot = RobotModel::npos;
  for (std::size_t f = 0; f < model_->feet().size(); ++f)
    if (model_->feet()[f].ankle_joint == joint) foot = f;
  return foot;
}

PluginSetup::ToeHeel PluginSetup::toe_heel(const std::string& toe_name, const std::string& heel_name,
                                           std::size_t ankle) const {
  const RobotModel& m = *model_;
  const std::size_t foot = foot_of_ankle(ankle);
  auto resolve = [&](const std::string& name, const char* key, bool toe) {
    const std::string at = params_pointer(std::string("/") + key);
    if (!name.empty()) return cell(name, at);
    if (foot == RobotModel::npos)
      fail(at, "no default load cell: joint " + quoted(m.joints()[ankle].name) + " attaches no foot",
           "a load-cell name", "\"\"", "name the cell explicitly");
    return toe ? m.feet()[foot].inner_cell : m.feet()[foot].outer_cell;
  };
  ToeHeel th;
  th.toe = resolve(toe_name, "toe_cell", true);
  th.heel = resolve(heel_name, "heel_cell", false);
  if (th.toe == th.heel)
    fail(params_pointer("/heel_cell"), "toe and heel are the same load cell", "two different cells",
         quoted(m.load_cells()[th.toe].name) + " twice");
  return th;
}

void ControlLaw::check_joints(std::span<const std::size_t> joints) const {
  const std::string at = setup_.pointer() + "/joints";
  if (joints.size() != traits_.joint_count) {
    const char* count = traits_.joint_count == 1 ? "one joint" : traits_.joint_count == 4 ? "four joints" : nullptr;
    const std::string n = count ? count : std::to_string(traits_.joint_count) + " joints";
    setup_.fail(at, std::string(traits_.name) + " drives exactly " + n, traits_.joints_expected,
                std::to_string(joints.size()) + " joint(s)", traits_.joints_hint);
  }
  const std::size_t nj = setup_.model().joints().size();
  for (std::size_t k = 0; k < joints.size(); ++k)
    if (joints[k] >= nj)
      setup_.fail(at + "/" + std::to_string(k), "joint index out of range", "< " + std::to_string(nj),
                  std::to_string(joints[k]));
}

void StateEstimator::check_capacity() const {
  const RobotModel& m = setup_.model();
  auto too_many = [&](const char* what, std::size_t n, std::size_t cap) {
    if (n > cap)
      setup_.fail(setup_.pointer(), std::string("too many ") + what, "at most " + std::to_string(cap),
                  std::to_string(n));
  };
  too_many("joints", m.joints().size(), kMaxJoints);
  too_many("links", m.links().size(), kMaxLinks);
  too_many("load cells", m.load_cells().size(), kMaxCells);
  too_many("feet", m.feet().size(), kMaxFeet);
}

}  // namespace zmpctl
