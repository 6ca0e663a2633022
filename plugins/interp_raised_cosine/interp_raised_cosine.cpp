// Interpolator "raised_cosine": the shared piecewise-segment profile of zmpctl/plugins/profile.hpp (plugins/common)
// with the raised-cosine (σ = ½(1 − cos πs)) shape.
#include <nlohmann/json.hpp>

#include "zmpctl/plugin.hpp"
#include "zmpctl/plugins/profile.hpp"

namespace {

class RaisedCosineInterpolator final : public zmpctl::profile::ProfileInterpolator {
 public:
  explicit RaisedCosineInterpolator(const nlohmann::json& params)
      : ProfileInterpolator("raised_cosine", params, &zmpctl::profile::raised_cosine) {}
};

}  // namespace

ZMPCTL_PLUGIN(
    zmpctl::Interpolator, RaisedCosineInterpolator,
    (zmpctl_plugin_descriptor{
        zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "raised_cosine", "interpolator", "1.0.0",
        "piecewise reference with raised-cosine segments (zero velocity at segment ends), then an optional seek rate",
        zmpctl::profile::kParamsSchema, R"(["analytic_rate", "seek"])"}))
