#pragma once
/// @file SensorFrame: what a real robot can measure, nothing more — encoder angles and
/// velocities (as paper angles θ, docs/model.md §2.2), the vertical force on each load cell,
/// and status flags. Fixed-size, so reading a frame never allocates.
#include <array>
#include <cstdint>

#include "zmpctl/types/limits.hpp"

namespace zmpctl {

struct SensorFrame {
  double t_s = 0.0;                            ///< backend time of the measurement
  std::uint64_t sequence = 0;                  ///< frame counter (robot: wire sequence)
  std::array<double, kMaxJoints> theta_rad{};  ///< θ_i, index = model joint index
  std::array<double, kMaxJoints> theta_dot_radps{};
  std::array<double, kMaxCells> cell_force_n{};  ///< normal (y) force, index = model cell index
  std::uint32_t status = 0;                      ///< bit set of SensorFlag
};

enum SensorFlag : std::uint32_t {
  kSensorOk = 0,
  kSensorStale = 1u << 0,      ///< no new data since the last read
  kSensorFault = 1u << 1,      ///< a sensor reported a fault
  kSensorSimulated = 1u << 2,  ///< the frame comes from a simulator
};

}  // namespace zmpctl
