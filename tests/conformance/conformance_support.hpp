#pragma once
// Shared rig of the backend conformance suite: every check runs against each backend in
// backends(), created through the real plugin loader.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/host/plugin_loader.hpp"

namespace zmpctl::conformance {

/// Printable names (doctest prints a const char* as a pointer).
inline std::string str(Status s) { return to_string(s); }
inline std::string str(ContactMode m) { return to_string(m); }

/// The backends the suite runs against: the one named by ZMPCTL_CONFORMANCE_BACKEND (ctest runs
/// every case once per backend, tests/CMakeLists.txt), else every simulated backend this build
/// produced (ZMPCTL_CONFORMANCE_BACKENDS, comma-separated, set by CMake).
inline const std::vector<std::string>& backends() {
  static const std::vector<std::string> names = [] {
    const char* one = std::getenv("ZMPCTL_CONFORMANCE_BACKEND");
    std::string list = (one && *one) ? one : ZMPCTL_CONFORMANCE_BACKENDS;
    std::vector<std::string> out;
    for (std::size_t start = 0; start <= list.size();) {
      const std::size_t end = std::min(list.find(',', start), list.size());
      if (end > start) out.push_back(list.substr(start, end - start));
      start = end + 1;
    }
    if (!(one && *one) && list.find("simbody") == std::string::npos)
      std::fprintf(stderr, "conformance: the simbody backend was not built: its cases are skipped\n");
    return out;
  }();
  return names;
}

/// Parameters each backend is tested with: its defaults (the scenario-level physics step of
/// 0.1 ms, docs/model.md §5).
inline nlohmann::json backend_params(const std::string& name) {
  (void)name;
  return nlohmann::json::object();
}

/// True if backend @p name declares every capability in @p needed (describe().capabilities);
/// otherwise the test is skipped for it with the reason printed, never passed silently.
inline bool has_capabilities(const std::string& name, std::initializer_list<const char*> needed);

inline PluginPtr<Backend> make_backend(const std::string& name) {
  return test::registry().create<Backend>(name, backend_params(name), "conformance", "/backends/" + name);
}

inline bool has_capabilities(const std::string& name, std::initializer_list<const char*> needed) {
  const BackendInfo info = make_backend(name)->describe();
  for (const char* cap : needed) {
    bool found = false;
    for (const auto& c : info.capabilities) found = found || c == cap;
    if (!found) {
      test::skip_case(name + ": no capability '" + cap + "'");
      return false;
    }
  }
  return true;
}

inline RobotModel single_link_model() {
  return RobotModel::from_file(test::source_path("configs/robots/single_link_l010.json").string());
}

/// One backend with a loaded model, stepped one physics step at a time (control period =
/// physics step), torques given as paper torques τ.
struct Rig {
  PluginPtr<Backend> backend;
  RobotModel model;
  Environment environment;
  double h = 0.0;
  SensorFrame frame{};
  ActuatorCommand command{};
  ContactRequest contacts{};
  Status last = Status::ok;

  Rig(const std::string& name, RobotModel m, Environment env)
      : backend(make_backend(name)), model(std::move(m)), environment(std::move(env)) {
    REQUIRE(backend);
    backend->load(model, environment);
    backend->activate();
    h = backend->physics_step_s();
    REQUIRE(h > 0.0);
    command.mode = ActuatorMode::torque;
    contacts.weld.fill(environment.contact == ContactMode::welded);
  }

  void reset(const InitialState& init) {
    backend->reset(init);
    last = backend->read(frame);
    REQUIRE(last == Status::ok);
  }

  /// write(τ) → advance(h) → read; returns the first non-ok status.
  Status step(double tau0) {
    command.tau_nm[0] = tau0;
    Status s = backend->write(command, contacts);
    const Status a = backend->advance(h);
    const Status r = backend->read(frame);
    if (s == Status::ok) s = a;
    if (s == Status::ok) s = r;
    last = s;
    return s;
  }

  /// step() that fails the test (with the status) unless it returns ok.
  void step_ok(double tau0) {
    const Status s = step(tau0);
    if (s != Status::ok)
      FAIL("step returned status " << str(s) << " at t = " << frame.t_s
                                   << " s: " << std::string(backend->fault_message()));
  }

  double total_cell_force() const {
    double sum = 0.0;
    for (std::size_t c = 0; c < model.load_cells().size(); ++c) sum += frame.cell_force_n[c];
    return sum;
  }
  double cell(const char* name) const { return frame.cell_force_n[model.cell_index(name)]; }

  /// Ground-truth world position of a load cell (requires the ground_truth capability).
  Vec2 cell_position(const char* name) const {
    LinkPoses poses{};
    REQUIRE(backend->ground_truth(poses));
    const LoadCell& c = model.load_cells()[model.cell_index(name)];
    return poses[c.link].apply(c.position_m);
  }
};

inline Environment environment(ContactMode mode) {
  Environment env;
  env.contact = mode;
  return env;
}

inline InitialState initial(double theta0, Vec2 base_position = {}) {
  InitialState init;
  init.theta_rad[0] = theta0;
  init.base_link = 0;
  init.base_pose.position = base_position;
  return init;
}

/// Ankle PD of the single-link robot (paper gains, docs/model.md §1.2: K_p = 500 > A L = 4.9).
inline double ankle_pd(const SensorFrame& f, double theta_d) {
  return 500.0 * (theta_d - f.theta_rad[0]) - 30.0 * f.theta_dot_radps[0];
}

}  // namespace zmpctl::conformance
