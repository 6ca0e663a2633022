#pragma once
/// @file McapLog: the rows of log.csv as MCAP messages (docs/logs.md), one JSON message per
/// channel and logged tick, log_time = round(t · 10⁹) ns:
///   /joint_states  position_rad, velocity_radps, effort_nm, each an object keyed by joint
///   /cop           cop_m, cop_ref_m, support (eq. (14)/(18) and its reference)
///   /phi           phi_rad (the sway angle, eq. (25))
///   /com           com_x_m
///   /load_cells    force_total_n, force_n keyed by cell
///   /phase         only when the phase changes (and at the first row): phase, index
///   /robot_frame   t_robot_s, sequence, flags (the robot backend's extra columns, when present)
///   /tf            foxglove.FrameTransforms: world → every link, by forward kinematics
///   /scene         foxglove.SceneUpdate, once: each link drawn in its own frame
/// Numbers are printed as log.csv prints them ("%.10g"), NaN as null, so that a reader
/// compares them with log.csv exactly.
///
/// Forward kinematics: log.csv holds joint angles, not the floating base, so the base is the
/// stance foot (support left/right; in double support or none, the last stance foot, the first
/// foot at the start) held at its reference pose; a slope's tilt is therefore not drawn.
#include <cstdint>
#include <string>
#include <vector>

#include "mcap_writer.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl {

class McapLog {
 public:
  /// @p names / @p labels: the recorder's columns and the labels of its label columns.
  McapLog(const RobotModel& model, std::vector<std::string> names, std::vector<std::vector<std::string>> labels,
          std::size_t chunk_bytes = 256 * 1024);

  /// Create the file and write its schemas and channels. Throws std::runtime_error.
  void open(const std::string& path);
  bool is_open() const noexcept { return writer_.is_open(); }
  /// Encode one row (names().size() doubles). Allocation-free.
  void write_row(const double* row) noexcept;
  /// Write the open chunk (false on a write error: error()).
  bool flush() { return writer_.flush_chunk(); }
  std::size_t pending_bytes() const noexcept { return writer_.chunk_bytes_pending(); }
  /// The summary section, with @p summary_json as the metadata record "summary" (key "json";
  /// none when empty).
  void finish(const std::string& summary_json);
  /// Close after the last chunk, without a summary (the file a killed run leaves).
  void abandon() noexcept { writer_.abandon(); }
  const std::string& error() const noexcept { return writer_.error(); }

  /// The channel topics, in channel-id order (id = index + 1).
  static std::vector<std::string> topics();

 private:
  std::size_t col(const std::string& name) const;
  std::size_t max_message_bytes() const;

  const RobotModel& model_;
  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> labels_;
  mcap::McapWriter writer_;
  // Columns (npos when absent).
  std::size_t t_, phase_, support_, cop_, cop_ref_, phi_, com_x_, force_total_, t_robot_, sequence_, flags_;
  std::vector<std::size_t> q_, qd_, tau_, cell_;
  std::uint16_t ch_joints_ = 0, ch_cop_ = 0, ch_phi_ = 0, ch_com_ = 0, ch_cells_ = 0, ch_phase_ = 0, ch_robot_ = 0,
                ch_tf_ = 0, ch_scene_ = 0;
  double last_phase_ = -1.0;
  bool first_row_ = true;
  std::size_t base_foot_ = 0;
  std::vector<double> theta_;  // sized at construction
  LinkPoses poses_{};
};

}  // namespace zmpctl
