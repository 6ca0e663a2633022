#pragma once
// Shared by the interpolator plugin tests: create a plugin through the real loader and
// configure it; numerical derivatives of a sampled reference.
#include <nlohmann/json.hpp>

#include <string>

#include "test_support.hpp"
#include "zmpctl/interpolator.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/setup.hpp"

namespace zmpctl::test {

inline PluginPtr<Interpolator> make_interpolator(const std::string& name, const nlohmann::json& params) {
  static const RobotModel model;
  static const Environment environment;
  auto p = registry().create<Interpolator>(name, params, "test.json", "/interp");
  p->configure(SetupContext{model, environment, 1e-3, "test.json", "/interp"});
  return p;
}

/// Central difference of the value, h in s.
inline double fd_rate(const Interpolator& in, double t, double h = 1e-6) {
  return (in.sample(t + h).value - in.sample(t - h).value) / (2.0 * h);
}
/// Central difference of the (analytic) rate: the acceleration.
inline double fd_accel(const Interpolator& in, double t, double h = 1e-6) {
  return (in.sample(t + h).rate - in.sample(t - h).rate) / (2.0 * h);
}

}  // namespace zmpctl::test
