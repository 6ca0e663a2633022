#pragma once
/// @file Piecewise-segment reference profiles, shared by the interpolator plugins
/// ("linear", "minimum_jerk", "raised_cosine"). Header-only so that each plugin carries its
/// own copy and no plugin depends on another.
///
/// A profile is anchored at (t0, y0) by start() and is a sequence of segments:
///   {"to": v,    "duration_s": T}   move to the absolute value v in T seconds
///   {"delta": d, "duration_s": T}   move by d from the previous segment's end in T seconds
///   {"hold_s": T}                   hold the previous segment's end for T seconds
/// Within a move from y_a to y_b over [t_a, t_a + T], with s = (t − t_a)/T ∈ [0, 1]:
///   y = y_a + (y_b − y_a)·σ(s),   y' = (y_b − y_a)·σ'(s)/T         (analytic rate)
/// where σ is the shape: linear σ = s, minimum jerk σ = 10s³ − 15s⁴ + 6s⁵, raised cosine
/// σ = ½(1 − cos πs). σ(0) = 0, σ(1) = 1 for every shape, so the value is continuous.
///
/// After the last segment (t_e, y_e) the reference holds y_e, or, with then_rate r ≠ 0,
/// keeps moving ("seek", docs/model.md §4): its rate is blended in from 0 to r with the time
/// constant τ = then_tau_s (τ = 0: the rate steps to r):
///   y' = r·(1 − e^{−(t−t_e)/τ}),   y = y_e + r·[(t − t_e) − τ·(1 − e^{−(t−t_e)/τ})].
/// Before t0 the value is y0 and the rate 0.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

#include "zmpctl/error.hpp"
#include "zmpctl/interpolator.hpp"
#include "zmpctl/plugin_params.hpp"
#include "zmpctl/reference.hpp"
#include "zmpctl/setup.hpp"

namespace zmpctl::profile {

/// Value and slope of a normalised shape at s ∈ [0, 1]: σ(s) and dσ/ds.
struct ShapeValue {
  double sigma = 0.0;
  double dsigma = 0.0;
};
using ShapeFn = ShapeValue (*)(double s) noexcept;

/// σ = s (constant rate; the rate jumps at segment ends).
inline ShapeValue linear(double s) noexcept { return {s, 1.0}; }

/// σ = 10s³ − 15s⁴ + 6s⁵: zero velocity and acceleration at both ends (Flash & Hogan).
inline ShapeValue minimum_jerk(double s) noexcept {
  const double s2 = s * s;
  return {s2 * s * (10.0 + s * (-15.0 + 6.0 * s)), 30.0 * s2 * (1.0 - s) * (1.0 - s)};
}

/// σ = ½(1 − cos πs): zero velocity at both ends. Two segments {+a, T}, {−a, T} give
/// a·½(1 − cos(2πt/(2T))), the hip profile of docs/model.md §4.
inline ShapeValue raised_cosine(double s) noexcept {
  constexpr double pi = std::numbers::pi;
  return {0.5 * (1.0 - std::cos(pi * s)), 0.5 * pi * std::sin(pi * s)};
}

/// Segment capacity, so sampling and starting never allocate.
inline constexpr std::size_t kMaxSegments = 16;

struct Segment {
  enum class Kind { to, delta, hold };
  Kind kind = Kind::hold;
  double value = 0.0;       ///< absolute target (to) or change (delta); unused for hold
  double duration_s = 0.0;  ///< > 0
};

/// Parsed parameters (STYLE #11). Units of values are those of the channel the profile
/// drives (rad for a joint angle, m for a CoP reference).
struct Params {
  std::array<Segment, kMaxSegments> segments{};
  std::size_t count = 0;
  double then_rate = 0.0;   ///< per second, after the last segment
  double then_tau_s = 0.0;  ///< blend time constant of then_rate, ≥ 0
};

/// JSON Schema (draft 7) of Params, shared by all profile interpolators.
inline constexpr const char* kParamsSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "segments": {
      "type": "array",
      "maxItems": 16,
      "default": [],
      "description": "profile segments after the anchor (t0, y0) taken at phase entry: {\"to\": v, \"duration_s\": T} moves to the absolute value v, {\"delta\": d, \"duration_s\": T} moves by d from the previous segment's end, {\"hold_s\": T} holds; values in the unit of the driven channel (rad, m), durations in s",
      "items": {
        "oneOf": [
          {
            "type": "object",
            "additionalProperties": false,
            "required": ["to", "duration_s"],
            "properties": {
              "to": {"type": "number", "minimum": -1000, "maximum": 1000, "default": 0,
                     "description": "absolute end value of the segment, unit of the channel (rad, m)"},
              "duration_s": {"type": "number", "exclusiveMinimum": 0, "maximum": 3600, "default": 1,
                             "description": "duration of the segment, s"}
            }
          },
          {
            "type": "object",
            "additionalProperties": false,
            "required": ["delta", "duration_s"],
            "properties": {
              "delta": {"type": "number", "minimum": -1000, "maximum": 1000, "default": 0,
                        "description": "change from the previous segment's end, unit of the channel (rad, m)"},
              "duration_s": {"type": "number", "exclusiveMinimum": 0, "maximum": 3600, "default": 1,
                             "description": "duration of the segment, s"}
            }
          },
          {
            "type": "object",
            "additionalProperties": false,
            "required": ["hold_s"],
            "properties": {
              "hold_s": {"type": "number", "exclusiveMinimum": 0, "maximum": 3600, "default": 1,
                         "description": "time to hold the previous segment's end value, s"}
            }
          }
        ]
      }
    },
    "then_rate": {
      "type": "number", "minimum": -100, "maximum": 100, "default": 0,
      "description": "rate at which the reference keeps moving after the last segment (seek, docs/model.md 4), unit of the channel per s (rad/s, m/s); 0 holds the last value"
    },
    "then_tau_s": {
      "type": "number", "minimum": 0, "maximum": 100, "default": 0,
      "description": "first-order time constant with which then_rate is blended in, s; 0 steps the rate"
    }
  }
})json";

namespace detail {
[[noreturn]] inline void bad_param(const std::string& pointer, const std::string& message, const std::string& expected,
                                   const std::string& found) {
  throw ConfigError(ConfigIssue{"", pointer, message, expected, found, ""});
}
inline double positive_number(const nlohmann::json& j, const char* key, const std::string& at) {
  const auto& v = j.at(key);
  if (!v.is_number() || !(v.get<double>() > 0.0) || !std::isfinite(v.get<double>()))
    bad_param(at + "/" + key, "bad segment duration", "a number > 0 (s)", v.dump());
  return v.get<double>();
}
}  // namespace detail

/// Parse @p params (already schema-validated by the host, which fills the schema's defaults:
/// every key is present). Throws ConfigError with a pointer relative to the params block on
/// malformed input.
inline Params parse_params(const nlohmann::json& params) {
  Params p;
  if (!params.is_object()) detail::bad_param("", "profile parameters must be an object", "object", params.dump());
  {
    const auto& segs = params::required(params, "segments");
    if (!segs.is_array() || segs.size() > kMaxSegments)
      detail::bad_param("/segments", "bad segment list",
                        "an array of at most " + std::to_string(kMaxSegments) + " segments",
                        segs.is_array() ? std::to_string(segs.size()) + " segments" : segs.dump());
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const auto& s = segs[i];
      const std::string at = "/segments/" + std::to_string(i);
      Segment seg;
      if (s.is_object() && s.contains("hold_s") && s.size() == 1) {
        seg.kind = Segment::Kind::hold;
        seg.duration_s = detail::positive_number(s, "hold_s", at);
      } else if (s.is_object() && s.size() == 2 && s.contains("duration_s") &&
                 (s.contains("to") || s.contains("delta"))) {
        const char* key = s.contains("to") ? "to" : "delta";
        seg.kind = s.contains("to") ? Segment::Kind::to : Segment::Kind::delta;
        if (!s.at(key).is_number() || !std::isfinite(s.at(key).get<double>()))
          detail::bad_param(at + "/" + key, "segment value is not a number", "a finite number", s.at(key).dump());
        seg.value = s.at(key).get<double>();
        seg.duration_s = detail::positive_number(s, "duration_s", at);
      } else {
        detail::bad_param(at, "bad segment",
                          "{\"to\": v, \"duration_s\": T}, {\"delta\": d, \"duration_s\": T} "
                          "or {\"hold_s\": T}",
                          s.dump());
      }
      p.segments[i] = seg;
    }
    p.count = segs.size();
  }
  {
    const auto& v = params::required(params, "then_rate");
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      detail::bad_param("/then_rate", "then_rate is not a number", "a finite number", v.dump());
    p.then_rate = v.get<double>();
  }
  {
    const auto& v = params::required(params, "then_tau_s");
    if (!v.is_number() || !(v.get<double>() >= 0.0) || !std::isfinite(v.get<double>()))
      detail::bad_param("/then_tau_s", "then_tau_s must be >= 0", "a number >= 0 (s)", v.dump());
    p.then_tau_s = v.get<double>();
  }
  return p;
}

/// The profile itself: anchored by start(), evaluated by sample(). No allocation after
/// construction; start/sample/finished are noexcept.
class Profile {
 public:
  Profile() = default;
  Profile(const Params& params, ShapeFn shape) noexcept : params_(params), shape_(shape) { start(0.0, 0.0); }

  /// Anchor at (t0, y0): precompute each segment's start time and start/end values.
  void start(double t0_s, double y0) noexcept {
    t0_ = t0_s;
    y0_ = y0;
    double t = t0_s, y = y0;
    for (std::size_t i = 0; i < params_.count; ++i) {
      const Segment& s = params_.segments[i];
      t_begin_[i] = t;
      y_begin_[i] = y;
      switch (s.kind) {
        case Segment::Kind::to:
          y = s.value;
          break;
        case Segment::Kind::delta:
          y += s.value;
          break;
        case Segment::Kind::hold:
          break;
      }
      y_end_[i] = y;
      t += s.duration_s;
    }
    t_end_ = t;
    y_end_final_ = y;
  }

  RefSample sample(double t_s) const noexcept {
    if (!(t_s > t0_)) return {y0_, 0.0};  // before (or at) the anchor; also catches NaN
    if (t_s >= t_end_) return tail(t_s - t_end_);
    // Few segments: a linear scan is cheaper than bookkeeping and is branch-predictable.
    std::size_t i = 0;
    while (i + 1 < params_.count && t_s >= t_begin_[i + 1]) ++i;
    const Segment& s = params_.segments[i];
    const double dy = y_end_[i] - y_begin_[i];
    if (s.kind == Segment::Kind::hold || dy == 0.0) return {y_begin_[i], 0.0};
    double u = (t_s - t_begin_[i]) / s.duration_s;
    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    const ShapeValue v = shape_(u);
    return {y_begin_[i] + dy * v.sigma, dy * v.dsigma / s.duration_s};
  }

  /// True once the last segment has ended (also while a then_rate seek is running).
  bool finished(double t_s) const noexcept { return t_s >= t_end_; }

  double start_time_s() const noexcept { return t0_; }
  double end_time_s() const noexcept { return t_end_; }
  double end_value() const noexcept { return y_end_final_; }
  const Params& params() const noexcept { return params_; }

 private:
  RefSample tail(double dt) const noexcept {
    const double r = params_.then_rate;
    if (r == 0.0) return {y_end_final_, 0.0};
    const double tau = params_.then_tau_s;
    if (tau <= 0.0) return {y_end_final_ + r * dt, r};
    const double e = std::exp(-dt / tau);
    return {y_end_final_ + r * (dt - tau * (1.0 - e)), r * (1.0 - e)};
  }

  Params params_{};
  ShapeFn shape_ = &linear;
  double t0_ = 0.0, y0_ = 0.0, t_end_ = 0.0, y_end_final_ = 0.0;
  std::array<double, kMaxSegments> t_begin_{}, y_begin_{}, y_end_{};
};

/// A complete Interpolator on a Profile; a plugin only picks the shape (and its name, for
/// messages). Nothing model-specific to configure (a profile is valid for any channel).
class ProfileInterpolator : public Interpolator {
 public:
  ProfileInterpolator(const char* name, const nlohmann::json& params, ShapeFn shape)
      : Interpolator(name), profile_(parse_params(params), shape) {}

  const Profile& profile() const noexcept { return profile_; }

 private:
  void do_start(double t0_s, double y0) noexcept override { profile_.start(t0_s, y0); }
  RefSample do_sample(double t_s) const noexcept override { return profile_.sample(t_s); }
  bool do_finished(double t_s) const noexcept override { return profile_.finished(t_s); }

  Profile profile_;
};

}  // namespace zmpctl::profile
