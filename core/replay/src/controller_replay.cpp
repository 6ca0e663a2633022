#include "zmpctl/replay/controller_replay.hpp"

#include <cmath>
#include <cstring>

#include "zmpctl/host/runner.hpp"
#include "zmpctl/replay/frame_player.hpp"

namespace zmpctl::replay {

namespace {

/// Bit for bit (so NaN equals the same NaN, and 0.0 differs from −0.0).
bool same_bits(double a, double b) noexcept { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

ControllerReplayResult replay_controller(const RecordedRun& run, const PluginRegistry& registry,
                                         const std::filesystem::path& out_dir) {
  require_full_rate_frames(run);
  ControllerReplayResult r;
  {
    Runner runner(run.scenario, registry, make_frame_player(recorded_frames(run), (run.dir / "frames.csv").string()));
    const RunResult rr = runner.run(out_dir);
    r.replay_stop = rr.message;
  }
  const LogTable replayed = LogTable::read_csv(out_dir / "frames.csv");
  const LogTable& recorded = *run.frames;
  const RobotModel& m = run.scenario.robot;
  r.ticks_recorded = recorded.rows();
  r.ticks_replayed = replayed.rows();
  r.ticks_compared = std::min(r.ticks_recorded, r.ticks_replayed);
  const auto& t = recorded.values("t_frame");
  std::vector<bool> differs(r.ticks_compared, false);
  {
    const auto& a = replayed.values("mode_cmd");
    const auto& b = recorded.values("mode_cmd");
    for (std::size_t i = 0; i < r.ticks_compared; ++i) differs[i] = differs[i] || !same_bits(a[i], b[i]);
  }
  for (const Joint& joint : m.joints()) {
    JointCommandDifference d;
    d.joint = joint.name;
    const auto& a = replayed.values("tau_cmd." + joint.name);
    const auto& b = recorded.values("tau_cmd." + joint.name);
    double sum2 = 0.0;
    for (std::size_t i = 0; i < r.ticks_compared; ++i) {
      if (same_bits(a[i], b[i])) continue;
      differs[i] = true;
      ++d.ticks_differing;
      const double e = std::abs(a[i] - b[i]);
      sum2 += std::isfinite(e) ? e * e : 0.0;
      if (!(e <= d.max_abs_nm)) {
        d.max_abs_nm = e;
        d.t_at_max_s = t[i] - t[0];
      }
    }
    d.rms_nm = r.ticks_compared ? std::sqrt(sum2 / static_cast<double>(r.ticks_compared)) : 0.0;
    r.joints.push_back(d);
  }
  for (std::size_t i = 0; i < r.ticks_compared; ++i)
    if (differs[i]) {
      ++r.ticks_differing;
      if (r.first_difference_tick < 0) {
        r.first_difference_tick = static_cast<std::int64_t>(i);
        r.first_difference_t_s = t[i] - t[0];
      }
    }
  r.exact = r.ticks_differing == 0 && r.ticks_recorded == r.ticks_replayed;
  return r;
}

nlohmann::json to_json(const ControllerReplayResult& r) {
  nlohmann::json j;
  j["mode"] = "controller";
  j["exact"] = r.exact;
  j["ticks_recorded"] = r.ticks_recorded;
  j["ticks_replayed"] = r.ticks_replayed;
  j["ticks_compared"] = r.ticks_compared;
  j["ticks_differing"] = r.ticks_differing;
  j["first_difference"] = r.first_difference_tick < 0
                              ? nlohmann::json(nullptr)
                              : nlohmann::json{{"tick", r.first_difference_tick}, {"t_s", r.first_difference_t_s}};
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& d : r.joints)
    joints.push_back({{"joint", d.joint},
                      {"ticks_differing", d.ticks_differing},
                      {"max_abs_nm", d.max_abs_nm},
                      {"t_at_max_s", d.t_at_max_s},
                      {"rms_nm", d.rms_nm}});
  j["joints"] = joints;
  j["replay_stop"] = r.replay_stop;
  return j;
}

}  // namespace zmpctl::replay
