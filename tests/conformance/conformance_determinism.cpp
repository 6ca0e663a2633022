// Conformance 6: the same run twice gives bit-identical frames (docs/architecture.md: simulators run in
// lockstep, the same result every run).
#include <algorithm>
#include <cstring>
#include <vector>

#include "conformance_support.hpp"

namespace zc = zmpctl::conformance;
using namespace zmpctl;

namespace {

// A run with contact changes: dropped from 5 mm (in unilateral mode the feet hit the ground,
// bounce and settle), the ankle held by a soft PD (K_d h / I_foot < 2, see the free-fall test)
// while the lean reference moves from 0 to 0.1 rad (raised cosine, 0.1 to 0.4 s); 0.5 s in all.
std::vector<SensorFrame> run(zc::Rig& rig) {
  rig.reset(zc::initial(0.0, {0.0, 0.005}));
  std::vector<SensorFrame> frames;
  frames.reserve(static_cast<std::size_t>(0.5 / rig.h) + 2);
  while (rig.frame.t_s < 0.5) {
    const double s = std::clamp((rig.frame.t_s - 0.1) / 0.3, 0.0, 1.0);
    const double theta_d = 0.1 * 0.5 * (1.0 - std::cos(M_PI * s));
    rig.step_ok(50.0 * (theta_d - rig.frame.theta_rad[0]) - 1.0 * rig.frame.theta_dot_radps[0]);
    frames.push_back(rig.frame);
  }
  return frames;
}

bool identical(const SensorFrame& a, const SensorFrame& b) {
  return std::memcmp(&a.t_s, &b.t_s, sizeof a.t_s) == 0 && a.sequence == b.sequence &&
         std::memcmp(a.theta_rad.data(), b.theta_rad.data(), sizeof a.theta_rad) == 0 &&
         std::memcmp(a.theta_dot_radps.data(), b.theta_dot_radps.data(), sizeof a.theta_dot_radps) == 0 &&
         std::memcmp(a.cell_force_n.data(), b.cell_force_n.data(), sizeof a.cell_force_n) == 0 && a.status == b.status;
}

std::size_t first_difference(const std::vector<SensorFrame>& a, const std::vector<SensorFrame>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i)
    if (!identical(a[i], b[i])) return i;
  return a.size() == b.size() ? static_cast<std::size_t>(-1) : n;
}

}  // namespace

TEST_CASE("conformance: identical runs give bit-identical frames") {
  for (const auto& name : zc::backends()) {
    CAPTURE(name);
    if (!zc::has_capabilities(name, {"unilateral", "welded", "slope", "external_force"})) continue;
    for (const ContactMode mode : {ContactMode::unilateral, ContactMode::welded}) {
      const std::string mode_name = zc::str(mode);
      CAPTURE(mode_name);
      Environment env = zc::environment(mode);
      env.slope_rad = 0.1;
      env.external_force_n = {0.5, 0.0};
      zc::Rig first(name, zc::single_link_model(), env);
      zc::Rig second(name, zc::single_link_model(), env);
      const auto a = run(first);
      const auto b = run(second);  // a second backend instance
      const auto c = run(first);   // the first one again, after reset
      REQUIRE(a.size() > 1000);
      // The run is not trivial: the body moved and the loads changed.
      CHECK(std::fabs(a.back().theta_rad[0]) > 0.05);
      CHECK(first_difference(a, b) == static_cast<std::size_t>(-1));
      CHECK(first_difference(a, c) == static_cast<std::size_t>(-1));
    }
  }
}
