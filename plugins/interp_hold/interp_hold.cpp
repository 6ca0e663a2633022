// Interpolator "hold": the reference stays at its value at phase entry (y0), rate 0.
// finished() turns true after duration_s (0: at once), so a guard can use it as a timer.
#include <nlohmann/json.hpp>

#include "zmpctl/interpolator.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "duration_s": {
      "type": "number", "minimum": 0, "maximum": 3600, "default": 0,
      "description": "time after phase entry at which finished() turns true, s; the value is held regardless"
    }
  }
})json";

struct Params {
  double duration_s;
};

// Every key is present: the host fills the schema's defaults.
Params parse(const nlohmann::json& j) { return Params{zmpctl::params::read_number(j, "duration_s")}; }

class HoldInterpolator final : public zmpctl::Interpolator {
 public:
  explicit HoldInterpolator(const nlohmann::json& params) : Interpolator("hold"), params_(parse(params)) {}

 private:
  void do_start(double t0_s, double y0) noexcept override {
    t0_ = t0_s;
    y0_ = y0;
  }
  zmpctl::RefSample do_sample(double /*t_s*/) const noexcept override { return {y0_, 0.0}; }
  bool do_finished(double t_s) const noexcept override { return t_s >= t0_ + params_.duration_s; }

  Params params_;
  double t0_ = 0.0, y0_ = 0.0;
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Interpolator, HoldInterpolator,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "hold", "interpolator", "1.0.0",
                  "holds the reference at its value at phase entry (rate 0)", kSchema, R"(["analytic_rate"])"}))
