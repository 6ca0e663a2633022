#pragma once
/// @file SetupContext: what a plugin may look at while it is configured (before any tick);
/// PluginSetup: the part of it a configured plugin keeps (its own copy of the model and the
/// environment, the control period, where its block is) with name look-ups that fail with a
/// did-you-mean; Stage: the lifecycle stage every plugin base checks.
#include <cstdint>
#include <optional>
#include <string>

#include "zmpctl/environment.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl {

struct SetupContext {
  const RobotModel& model;
  const Environment& environment;
  double control_period_s = 1e-3;
  std::string file;     ///< config file, for error messages
  std::string pointer;  ///< JSON pointer of the plugin's block, for error messages
};

/// Lifecycle of every plugin object: created → configure() → configured → start()/reset() →
/// started → per-tick calls. The plugin bases refuse calls out of this order.
enum class Stage : std::uint8_t { created, configured, started };

/// Name of a stage, for messages (static storage).
constexpr const char* to_string(Stage s) noexcept {
  switch (s) {
    case Stage::created:
      return "created";
    case Stage::configured:
      return "configured";
    case Stage::started:
      return "started";
  }
  return "?";
}

/// What a plugin base keeps of its SetupContext, so that no plugin copies it: the model and
/// the environment (copied once, so a plugin never refers to the host's), the control period
/// and the file / JSON pointer of the plugin's block. The look-ups throw ConfigError naming
/// the file, the pointer @p at, the candidates and the closest one ("did you mean").
class PluginSetup {
 public:
  /// Copy @p ctx. @p plugin: the plugin's name, for messages.
  void bind(const SetupContext& ctx, const char* plugin);
  bool bound() const noexcept { return model_.has_value(); }

  const RobotModel& model() const noexcept { return *model_; }
  const Environment& environment() const noexcept { return environment_; }
  double control_period_s() const noexcept { return control_period_s_; }
  const std::string& file() const noexcept { return file_; }
  /// JSON pointer of the plugin's block, e.g. "/phases/ss/laws/0".
  const std::string& pointer() const noexcept { return pointer_; }
  /// pointer() + "/params" + @p sub, e.g. params_pointer("/toe_cell").
  std::string params_pointer(const std::string& sub = "") const { return pointer_ + "/params" + sub; }
  const char* plugin() const noexcept { return plugin_; }

  /// Throw a ConfigError at @p at (a full pointer) in this plugin's file.
  [[noreturn]] void fail(const std::string& at, std::string message, std::string expected, std::string found,
                         std::string hint = "") const;

  /// Index of the joint / load cell / foot / link named @p name; throws ConfigError at @p at
  /// when the model has none of that name.
  std::size_t joint(const std::string& name, const std::string& at) const;
  std::size_t cell(const std::string& name, const std::string& at) const;
  std::size_t foot(const std::string& name, const std::string& at) const;
  std::size_t link(const std::string& name, const std::string& at) const;
  /// The foot attached by @p joint (its ankle), RobotModel::npos if none.
  std::size_t foot_of_ankle(std::size_t joint) const noexcept;

  /// The toe and heel load cells T and H of paper Sec. II on the foot attached by @p ankle:
  /// the cells named by the params keys toe_cell / heel_cell (@p toe_name, @p heel_name), or,
  /// when a name is empty, the foot's inner (T) / outer (H) cell. Throws ConfigError for an
  /// unknown name, an empty name when @p ankle attaches no foot, and T = H.
  struct ToeHeel {
    std::size_t toe = 0, heel = 0;
  };
  ToeHeel toe_heel(const std::string& toe_name, const std::string& heel_name, std::size_t ankle) const;

 private:
  std::optional<RobotModel> model_;
  Environment environment_;
  double control_period_s_ = 0.0;
  std::string file_, pointer_;
  const char* plugin_ = "";
};

}  // namespace zmpctl
