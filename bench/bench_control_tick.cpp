// BM_ControlTick: one control tick of the balance controller — estimator update, law
// update and actuator output — through the real plugins, on a synthetic sensor frame.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "zmpctl/host/actuator.hpp"
#include "zmpctl/estimator.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/recorder.hpp"
#include "zmpctl/host/run_setup.hpp"

namespace {

const zmpctl::PluginRegistry& registry() {
  static const zmpctl::PluginRegistry r({ZMPCTL_PLUGIN_DIR});
  return r;
}

// The tick, and with log_format (1: csv, 2: csv + mcap) its row appended to a recorder that
// streams it from its writer thread meanwhile (docs/logs.md), as Runner::tick() does.
void control_tick(benchmark::State& st, int log_format) {
  using namespace zmpctl;
  const RobotModel model = RobotModel::from_file(ZMPCTL_SOURCE_DIR "/configs/robots/single_link_l010.json");
  const Environment env;
  const SetupContext ctx{model, env, 1e-3, "bench", ""};
  auto estimator = registry().create<StateEstimator>(
      "cop_estimator", nlohmann::json{{"sway", {{"plus", {"ankle"}}, {"minus", nlohmann::json::array()}}}}, "bench",
      "/estimator");
  estimator->configure(ctx);
  auto law = registry().create<ControlLaw>("cop_balance", nlohmann::json{{"toe_cell", "toe"}, {"heel_cell", "heel"}},
                                           "bench", "/law");
  const std::size_t joints[] = {0};
  law->configure(ctx, joints);
  ActuatorLimits limits;
  for (auto& l : limits.torque_limit_nm) l = 20.0;
  for (auto& l : limits.rate_limit_nmps) l = INFINITY;
  ActuatorOutput actuator(model, limits, 1e-3);

  SensorFrame frame;
  frame.theta_rad[0] = 0.05;
  frame.cell_force_n[0] = 13.0;
  frame.cell_force_n[1] = 12.0;
  State state;
  estimator->reset(frame);
  (void)estimator->update(frame, state);
  JointTorques torques;
  law->start(state, torques);
  ActuatorCommand command;
  double t = 0.0;
  const auto columns = LogSchema::names(model);
  Recorder rec(columns, 1000000);
  rec.set_labels(LogSchema::kPhase, {"balance"});
  rec.set_labels(LogSchema::kSupport, LogSchema::support_labels());
  rec.allocate();
  const auto dir = std::filesystem::temp_directory_path() / "zmpctl-bench-log";
  std::filesystem::create_directories(dir);
  if (log_format == 2) rec.also_mcap(dir / "log.mcap", model);
  if (log_format >= 1) rec.stream_to(dir / "log.csv");
  for (auto _ : st) {
    t += 1e-3;
    frame.t_s = t;
    frame.theta_rad[0] = 0.05 + 1e-3 * std::sin(t);
    (void)estimator->update(frame, state);
    (void)law->update(state, {}, torques);
    (void)actuator.apply(t, torques, command);
    benchmark::DoNotOptimize(command);
    if (log_format >= 1) {
      if (double* row = rec.next_row()) {
        for (std::size_t c = 0; c < columns.size(); ++c) row[c] = t + static_cast<double>(c);
        row[LogSchema::kPhase] = 0.0;
        row[LogSchema::kSupport] = 4.0;
        row[LogSchema::kCop] = state.cop_m;
      }
    }
  }
  rec.close();
  rec.finish_mcap("{}");
}
void BM_ControlTick(benchmark::State& st) { control_tick(st, 0); }
void BM_ControlTickLogCsv(benchmark::State& st) { control_tick(st, 1); }
void BM_ControlTickLogMcap(benchmark::State& st) { control_tick(st, 2); }

BENCHMARK(BM_ControlTick);
// A recorder of 10^6 rows: as many iterations, so that no row is dropped.
BENCHMARK(BM_ControlTickLogCsv)->Iterations(1000000);
BENCHMARK(BM_ControlTickLogMcap)->Iterations(1000000);

}  // namespace

BENCHMARK_MAIN();
