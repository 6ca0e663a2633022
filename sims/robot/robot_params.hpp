#pragma once
// Parameters of the robot backend (the "backends.robot" block of a scenario) and their JSON
// Schema. Calibration and limits are keyed by joint / load-cell name and resolved against the
// model in load().
#include <nlohmann/json_fwd.hpp>

#include <map>
#include <string>
#include <utility>

namespace zmpctl::robot {

/// θ = direction·(raw − zero_rad), θ' = direction·raw_velocity; torques go out as direction·τ.
struct EncoderCalibration {
  double direction = 1.0;
  double zero_rad = 0.0;
};
/// F [N] = scale_n_per_unit·(raw − zero).
struct CellCalibration {
  double scale_n_per_unit = 1.0;
  double zero = 0.0;
};

struct RobotParams {
  std::string address = "127.0.0.1:47001";  ///< the robot's I/O computer
  std::string bind = "0.0.0.0:0";           ///< local endpoint of the host
  double watchdog_s = 0.02;                 ///< no valid sensor frame this long: safe mode, fault
  int dry_read_frames = 50;                 ///< plausible frames required before torque is enabled
  double dry_read_timeout_s = 2.0;          ///< time allowed to collect them
  double initial_tolerance_rad = 0.3;       ///< |θ − initial θ| allowed at start-up, per joint
  double max_joint_speed_radps = 50.0;      ///< plausible encoder speed at start-up (robot at rest)
  double load_cell_max_n = 0.0;             ///< plausible |F| of one cell; 0 = 4·m·g
  double weight_tolerance = 0.5;            ///< |ΣF − m g cos α| ≤ tol·m g at start-up
  int safe_repeats = 3;                     ///< safe commands sent at shutdown / on a fault (UDP may lose one)
  std::map<std::string, EncoderCalibration> encoders;
  std::map<std::string, CellCalibration> cells;
  std::map<std::string, double> torque_limit_nm;                      ///< default: the model's
  std::map<std::string, std::pair<double, double>> joint_limits_rad;  ///< default: the model's
};

/// Parse @p params (already schema-checked); throws ConfigError for what the schema cannot say.
RobotParams parse_params(const nlohmann::json& params);

extern const char* const kParamsSchema;
/// The backend's capabilities, for its descriptor and its describe() alike.
inline constexpr const char* kCapabilities = R"(["unilateral", "realtime"])";

}  // namespace zmpctl::robot
