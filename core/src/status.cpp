#include "zmpctl/status.hpp"

#include "zmpctl/environment.hpp"
#include "zmpctl/state.hpp"

#include <cmath>

namespace zmpctl {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::not_finite:
      return "not_finite";
    case Status::runaway:
      return "runaway";
    case Status::engine_error:
      return "engine_error";
    case Status::sensor_fault:
      return "sensor_fault";
    case Status::no_contact:
      return "no_contact";
    case Status::limit_clamped:
      return "limit_clamped";
    case Status::timeout:
      return "timeout";
    case Status::not_configured:
      return "not_configured";
    case Status::kCount:
      break;
  }
  return "unknown";
}

const char* to_string(Support s) noexcept {
  switch (s) {
    case Support::none:
      return "none";
    case Support::double_support:
      return "double";
    case Support::left:
      return "left";
    case Support::right:
      return "right";
    case Support::single:
      return "single";
  }
  return "none";
}

const char* to_string(ContactMode m) noexcept { return m == ContactMode::welded ? "welded" : "unilateral"; }

Vec2 Environment::gravity_vector() const noexcept {
  return {-gravity_mps2 * std::sin(slope_rad), -gravity_mps2 * std::cos(slope_rad)};
}

}  // namespace zmpctl
