// Interpolator "smoothstep": from the value at phase entry y0 to a target y1 in T seconds along
// the cubic smoothstep, after an optional delay d:
//
//   s = clamp((t - t0 - d) / T, 0, 1),   y = y0 + (y1 - y0) (3 s^2 - 2 s^3),
//   y' = (y1 - y0) 6 s (1 - s) / T
//
// Zero rate at both ends (a gentler start than a ramp, for a weight shift or a hip swing).
#include <nlohmann/json.hpp>

#include <algorithm>

#include "zmpctl/interpolator.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/plugin_params.hpp"

namespace {

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "required": ["to", "duration_s"],
  "properties": {
    "to": {"type": "number", "description": "target value y1, in the unit of the channel"},
    "duration_s": {"type": "number", "exclusiveMinimum": 0, "maximum": 3600, "description": "T, s"},
    "delay_s": {"type": "number", "minimum": 0, "maximum": 3600, "default": 0, "description": "d, s"}
  }
})json";

class Smoothstep final : public zmpctl::Interpolator {
 public:
  // The host has validated params against kSchema: "to" and "duration_s" are present.
  // delay_s is filled from the schema's default by the host.
  explicit Smoothstep(const nlohmann::json& params)
      : Interpolator("smoothstep"),
        y1_(params.at("to").get<double>()),
        duration_s_(params.at("duration_s").get<double>()),
        delay_s_(zmpctl::params::read_number(params, "delay_s")) {}

 private:
  // The base class checks the call order; these may assume start() came first.
  void do_start(double t0_s, double y0) noexcept override {
    t0_s_ = t0_s;
    y0_ = y0;
  }

  zmpctl::RefSample do_sample(double t_s) const noexcept override {
    const double s = std::clamp((t_s - t0_s_ - delay_s_) / duration_s_, 0.0, 1.0);
    const double dy = y1_ - y0_;
    return {y0_ + dy * s * s * (3.0 - 2.0 * s), dy * 6.0 * s * (1.0 - s) / duration_s_};
  }

  bool do_finished(double t_s) const noexcept override { return t_s >= t0_s_ + delay_s_ + duration_s_; }

  double y1_, duration_s_, delay_s_;
  double t0_s_ = 0.0, y0_ = 0.0;
};

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Interpolator, Smoothstep,
              (zmpctl_plugin_descriptor{
                  zmpctl::kPluginAbiVersion, sizeof(zmpctl_plugin_descriptor), "smoothstep", "interpolator", "1.0.0",
                  "example: cubic smoothstep from the value at entry to a target", kSchema, R"(["analytic_rate"])"}))
