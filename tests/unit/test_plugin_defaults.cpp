// A parameter's default lives in one place, the plugin's schema (plugin_params.hpp): the host
// fills every "default" of the schema, nested objects included, before it creates a plugin,
// and the plugins under plugins/ carry no default of their own (created with a key missing,
// through the raw ABI, they refuse). So the value a plugin uses for an omitted key is the
// schema's; the last case checks that on the torque of two laws against their schema's gains.
#include <doctest/doctest.h>

#include <dlfcn.h>

#include <nlohmann/json.hpp>

#include <array>
#include <fstream>
#include <string>

#include "test_support.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/setup.hpp"
#include "zmpctl/state.hpp"

namespace {

using nlohmann::json;

/// The defaults a schema declares, written out here from the schema alone: every property with
/// a "default", and inside object properties (given by their own default) their properties'.
json declared_defaults(const json& schema) {
  json out = json::object();
  if (!schema.contains("properties")) return out;
  for (const auto& [key, prop] : schema["properties"].items()) {
    if (!prop.contains("default")) continue;
    json value = prop["default"];
    if (value.is_object() && prop.contains("properties")) value.update(declared_defaults(prop), true);
    out[key] = value;
  }
  return out;
}

/// The kinds whose plugins live in plugins/ (the backends are built under sims/).
bool in_plugins_folder(const zmpctl::PluginInfo& p) {
  return p.kind == "law" || p.kind == "estimator" || p.kind == "interpolator";
}

/// Create through the raw ABI, without the host's schema step: "" on success, else the error.
std::string create_raw(const zmpctl::PluginInfo& info, const json& params) {
  void* lib = dlopen(info.path.c_str(), RTLD_NOW | RTLD_LOCAL);
  REQUIRE(lib != nullptr);
  using CreateFn = void* (*)(const char*, char*, std::size_t);
  using DestroyFn = void (*)(void*);
  auto create = reinterpret_cast<CreateFn>(dlsym(lib, "zmpctl_plugin_create"));
  auto destroy = reinterpret_cast<DestroyFn>(dlsym(lib, "zmpctl_plugin_destroy"));
  const bool symbols = create != nullptr && destroy != nullptr;
  REQUIRE(symbols);
  std::array<char, 512> error{};
  const std::string text = params.dump();
  void* object = create(text.c_str(), error.data(), error.size());
  if (object) destroy(object);
  dlclose(lib);
  return object ? "" : std::string(error.data());
}

}  // namespace

TEST_CASE("plugin defaults: the host fills every schema default, nested objects included") {
  std::size_t checked = 0;
  for (const auto& info : zmpctl::test::registry().plugins()) {
    CAPTURE(info.name);
    const json filled = zmpctl::PluginRegistry::validate_params(info, json::object(), "test.json", "/p");
    CHECK(filled == declared_defaults(info.params_schema));
    ++checked;
  }
  CHECK(checked >= 10);
  // Nested: cop_balance's plant numbers and joint_pd's gravity compensation are filled too.
  const auto& cb = zmpctl::test::registry().find("law", "cop_balance", "test.json", "/p");
  const json f = zmpctl::PluginRegistry::validate_params(cb, json::object(), "test.json", "/p");
  CHECK(f["plant"]["al_nm"] == 0);
  CHECK(f["plant"]["inertia_kgm2"] == 0);
  // A given object keeps its values and gets the rest.
  const json g = zmpctl::PluginRegistry::validate_params(cb, {{"plant", {{"al_nm", 3.5}}}}, "test.json", "/p");
  CHECK(g["plant"]["al_nm"] == 3.5);
  CHECK(g["plant"]["half_length_m"] == 0);
}

TEST_CASE("plugin defaults: the plugins in plugins/ have none of their own (a missing key is refused)") {
  std::size_t checked = 0;
  for (const auto& info : zmpctl::test::registry().plugins()) {
    if (!in_plugins_folder(info) || info.path.string().find("broken") != std::string::npos) continue;
    CAPTURE(info.name);
    const json full = declared_defaults(info.params_schema);
    CHECK(create_raw(info, full).empty());  // every key given: accepted
    for (const auto& [key, value] : full.items()) {
      CAPTURE(key);
      json missing = full;
      missing.erase(key);
      CHECK(create_raw(info, missing).find("missing parameter") != std::string::npos);
    }
    ++checked;
  }
  CHECK(checked == 10);  // 1 estimator, 5 laws, 4 interpolators
}

TEST_CASE("plugin defaults: an omitted gain is the schema's (joint_pd, joint_position torques)") {
  std::ifstream in(zmpctl::test::source_path("configs/robots/biped5_xf07.json"));
  const auto model = zmpctl::RobotModel::from_json(json::parse(in), "biped5_xf07.json");
  const zmpctl::Environment env;
  const std::size_t j = model.joint_index("left_hip");
  const std::array<std::size_t, 1> joints{j};
  for (const char* name : {"joint_pd", "joint_position"}) {
    CAPTURE(name);
    const auto& info = zmpctl::test::registry().find("law", name, "test.json", "/p");
    const double kp = info.params_schema["properties"]["kp"]["default"].get<double>();
    const double kd = info.params_schema["properties"]["kd"]["default"].get<double>();
    auto law = zmpctl::test::registry().create<zmpctl::ControlLaw>(name, json::object(), "test.json", "/p");
    law->configure(zmpctl::SetupContext{model, env, 1e-3, "test.json", "/p"}, joints);
    zmpctl::State s;
    s.theta_rad[j] = 1.2;
    s.theta_dot_radps[j] = 0.3;
    law->start(s, zmpctl::JointTorques{});
    const std::array<zmpctl::RefSample, 1> ref{zmpctl::RefSample{1.25, 0.1}};
    zmpctl::JointTorques out;
    REQUIRE(law->update(s, ref, out) == zmpctl::Status::ok);
    // joint_pd with feed-forward (its schema default): Kp e + Kd (theta_ref' - theta');
    // joint_position: Kp e - Kd theta'.
    const double rate = std::string(name) == "joint_pd" ? 0.1 - 0.3 : -0.3;
    CHECK(out.tau_nm[j] == doctest::Approx(kp * 0.05 + kd * rate).epsilon(1e-12));
  }
}
