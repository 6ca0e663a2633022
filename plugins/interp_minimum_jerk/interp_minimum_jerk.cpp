// Interpolator "minimum_jerk": the shared piecewise-segment profile of zmpctl/plugins/profile.hpp (plugins/common)
// with the minimum-jerk (σ = 10s³ − 15s⁴ + 6s⁵) shape.
#include <nlohmann/json.hpp>

#include "zmpctl/plugin.hpp"
#include "zmpctl/plugins/profile.hpp"

namespace {

class MinimumJerkInterpolator final : public zmpctl::profile::ProfileInterpolator {
 public:
  explicit MinimumJerkInterpolator(const nlohmann::json& params)
      : ProfileInterpolator("minimum_jerk", params, &zmpctl::profile::minimum_jerk) {}
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Interpolator, MinimumJerkInterpolator,
              (zmpctl_plugin_descriptor{zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "minimum_jerk",
                                        "interpolator", "1.0.0",
                                        "piecewise reference with minimum-jerk segments (zero velocity and "
                                        "acceleration at segment ends), then an optional seek rate",
                                        zmpctl::profile::kParamsSchema, R"(["analytic_rate", "seek"])"}))
