// BM_ControlTick: one control tick of the balance controller — estimator update, law
// update and actuator output — through the real plugins, on a synthetic sensor frame.
#include <benchmark/benchmark.h>

#include <cmath>

#include "zmpctl/host/actuator.hpp"
#include "zmpctl/estimator.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/host/plugin_loader.hpp"

namespace {

const zmpctl::PluginRegistry& registry() {
  static const zmpctl::PluginRegistry r({ZMPCTL_PLUGIN_DIR});
  return r;
}

void BM_ControlTick(benchmark::State& st) {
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
  for (auto _ : st) {
    t += 1e-3;
    frame.t_s = t;
    frame.theta_rad[0] = 0.05 + 1e-3 * std::sin(t);
    (void)estimator->update(frame, state);
    (void)law->update(state, {}, torques);
    (void)actuator.apply(t, torques, command);
    benchmark::DoNotOptimize(command);
  }
}
BENCHMARK(BM_ControlTick);

}  // namespace

BENCHMARK_MAIN();
