// Interpolator "linear": the shared piecewise-segment profile of zmpctl/plugins/profile.hpp (plugins/common)
// with the linear (σ = s) shape.
#include <nlohmann/json.hpp>

#include "zmpctl/plugin.hpp"
#include "zmpctl/plugins/profile.hpp"

namespace {

class LinearInterpolator final : public zmpctl::profile::ProfileInterpolator {
 public:
  explicit LinearInterpolator(const nlohmann::json& params)
      : ProfileInterpolator("linear", params, &zmpctl::profile::linear) {}
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Interpolator, LinearInterpolator,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "linear", "interpolator", "1.0.0",
                  "piecewise reference with linear segments (constant rate), then an optional seek rate",
                  zmpctl::profile::kParamsSchema, R"(["analytic_rate", "seek"])"}))
