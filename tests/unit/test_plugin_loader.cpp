// The host side of the plugin ABI, against real shared libraries built by
// tests/plugins_broken: one good law (test_ok), one whose constructor throws,
// and one library or file per way a handshake can fail.
#include <doctest/doctest.h>
#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/law.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/plugin.hpp"
#include "zmpctl/host/plugin_loader.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using zmpctl::ConfigError;
using zmpctl::ConfigIssue;
using zmpctl::ControlLaw;
using zmpctl::PluginError;
using zmpctl::PluginInfo;
using zmpctl::PluginRegistry;

fs::path broken_dir() {
  if (const char* dir = std::getenv("ZMPCTL_BROKEN_PLUGIN_DIR")) return dir;
  return zmpctl::test::binary_path("tests/broken_plugins");
}

fs::path broken(const std::string& name) { return broken_dir() / ("zmpctl_" + name + ".so"); }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The message of the PluginError that inspect() throws for broken/zmpctl_<name>.so.
std::string inspect_error(const std::string& name) {
  try {
    PluginRegistry::inspect(broken(name));
  } catch (const PluginError& e) {
    return e.what();
  }
  FAIL("inspect(" << broken(name) << ") did not throw PluginError");
  return "";
}

// The issues of the ConfigError that validate_params throws.
std::vector<ConfigIssue> param_issues(const PluginInfo& info, const json& params) {
  try {
    PluginRegistry::validate_params(info, params, "robot.json", "/laws/0");
  } catch (const ConfigError& e) {
    return e.issues();
  }
  FAIL("validate_params accepted " << params.dump());
  return {};
}

const PluginInfo& test_ok() {
  static const PluginInfo info = PluginRegistry::inspect(broken("test_ok"));
  return info;
}

// Whether the dynamic linker has @p lib mapped (RTLD_NOLOAD never loads it).
bool is_mapped(const fs::path& lib) {
  void* handle = ::dlopen(lib.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (handle) ::dlclose(handle);
  return handle != nullptr;
}

// A second handle on an already-loaded test_ok, to read its counters; it pins the library
// while it lives.
class TestOkProbe {
 public:
  explicit TestOkProbe(const fs::path& lib) : handle_(::dlopen(lib.c_str(), RTLD_NOW | RTLD_NOLOAD)) {
    REQUIRE_MESSAGE(handle_ != nullptr, lib << " is not loaded");
  }
  ~TestOkProbe() {
    if (handle_) ::dlclose(handle_);
  }
  TestOkProbe(const TestOkProbe&) = delete;
  TestOkProbe& operator=(const TestOkProbe&) = delete;

  int live_objects() const { return function<int()>("zmpctl_test_ok_live_objects")(); }
  json last_params() const { return json::parse(function<const char*()>("zmpctl_test_ok_last_params")()); }

 private:
  template <class Signature>
  Signature* function(const char* symbol) const {
    void* address = ::dlsym(handle_, symbol);
    REQUIRE_MESSAGE(address != nullptr, "missing " << symbol);
    Signature* fn = nullptr;
    std::memcpy(&fn, &address, sizeof fn);  // object → function pointer, without UB casts
    return fn;
  }
  void* handle_;
};

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value, 1);
    else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_.c_str(), old_->c_str(), 1);
    else ::unsetenv(name_.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

/// One tick of a law created from tests/plugins_broken, configured on the one-joint robot and
/// started: the torque it commands for joint 0 at (θ, θ').
double update_torque(ControlLaw& law, double theta_rad, double theta_dot_radps) {
  const auto model =
      zmpctl::RobotModel::from_file(zmpctl::test::source_path("configs/robots/single_link_l010.json").string());
  const zmpctl::Environment env;
  const std::array<std::size_t, 1> joints{0};
  law.configure(zmpctl::SetupContext{model, env, 1e-3, "test.json", "/law"}, joints);
  zmpctl::State state;
  state.theta_rad[0] = theta_rad;
  state.theta_dot_radps[0] = theta_dot_radps;
  zmpctl::JointTorques out;
  CHECK(law.update(state, {}, out) == zmpctl::Status::not_configured);  // update before start
  law.start(state, out);
  const zmpctl::Status status = law.update(state, {}, out);
  CHECK(status == zmpctl::Status::ok);
  CHECK(out.driven[0]);
  return out.tau_nm[0];
}

// Every broken file in the directory, and the fact its message must contain.
const std::vector<std::pair<std::string, std::string>> kBrokenFiles = {
    {"abi_mismatch", "plugin ABI version 99, host expects " + std::to_string(zmpctl::kPluginAbiVersion)},
    {"abi_sdk_major", "plugin built against zmpctl SDK 2."},
    {"abi_sdk_minor", "plugin built against zmpctl SDK 1."},
    {"abi_interface_hash", "(interface 0000000000000000)"},
    {"abi_abi_tag", "plugin compiled for C++ ABI \"libc++ abi 1 itanium 1002 x86_64\""},
    {"abi_type_size", "State: plugin "},
    {"glibcxx_debug", "debug-containers"},
    {"old_sdk", "missing symbol zmpctl_plugin_abi: built against a zmpctl SDK older than 1.0"},
    {"bad_capabilities", "capabilities must be a JSON array of strings"},
    {"bad_schema", "params_schema is not valid JSON"},
    {"descriptor_abi", "descriptor abi_version " + std::to_string(zmpctl::kPluginAbiVersion + 1) + ", host expects " +
                           std::to_string(zmpctl::kPluginAbiVersion)},
    {"descriptor_size", "descriptor size 24 bytes"},
    {"invalid_schema", "params_schema is not a valid JSON Schema"},
    {"missing_create", "missing symbol zmpctl_plugin_create"},
    {"no_symbols", "not a zmpctl plugin"},
    {"not_a_plugin", "not a loadable shared library"},
    {"schema_not_object", "params_schema must be a JSON object"},
    {"undefined_symbol", "undefined symbol: zmpctl_test_function_that_does_not_exist"},
    {"unknown_kind", "unknown kind \"controller\""},
};

}  // namespace

TEST_SUITE("plugin_loader") {
  // ---- inspect ------------------------------------------------------------------------------

  TEST_CASE("inspect reads the descriptor of a good plugin") {
    const PluginInfo& info = test_ok();
    CHECK(info.path == broken("test_ok"));
    CHECK(info.name == "test_ok");
    CHECK(info.kind == "law");
    CHECK(info.version == "1.2.3");
    CHECK(info.summary == "minimal law for the loader tests");
    CHECK(info.capabilities == std::vector<std::string>{"test", "joint_pd"});
    REQUIRE(info.params_schema.is_object());
    CHECK(info.params_schema.at("properties").at("kp").at("default") == 1);
    // PluginInfo is a plain copyable value.
    const PluginInfo copy = info;
    CHECK(copy.name == info.name);
  }

  TEST_CASE("inspect refuses a file that does not exist") {
    const fs::path missing = broken_dir() / "zmpctl_no_such_plugin.so";
    try {
      PluginRegistry::inspect(missing);
      FAIL("no exception");
    } catch (const PluginError& e) {
      CHECK(std::string(e.what()) == missing.string() + ": file does not exist");
    }
  }

  TEST_CASE("inspect refuses a file that is not a loadable shared library") {
    const std::string text = inspect_error("not_a_plugin");
    CHECK(contains(text, broken("not_a_plugin").string() + ": not a loadable shared library: "));
    CHECK(contains(text, "invalid ELF header"));  // dlerror()'s own words

    // RTLD_NOW: a missing dependency is reported at load time, naming the symbol.
    const std::string needy = inspect_error("undefined_symbol");
    CHECK(contains(needy, broken("undefined_symbol").string() + ": not a loadable shared library: "));
    CHECK(contains(needy, "undefined symbol: zmpctl_test_function_that_does_not_exist"));
  }

  TEST_CASE("inspect names the missing ABI symbols") {
    const std::string none = inspect_error("no_symbols");
    CHECK(contains(none, broken("no_symbols").string() + ": missing symbols "));
    for (const char* symbol : {"zmpctl_plugin_abi_version", "zmpctl_plugin_abi", "zmpctl_plugin_describe",
                               "zmpctl_plugin_create", "zmpctl_plugin_destroy"}) {
      CHECK_MESSAGE(contains(none, symbol), none);
    }
    CHECK(contains(none, "not a zmpctl plugin"));

    const std::string one = inspect_error("missing_create");
    CHECK(one == broken("missing_create").string() + ": missing symbol zmpctl_plugin_create; not a zmpctl plugin");
  }

  TEST_CASE("inspect refuses an ABI mismatch before it reads the descriptor") {
    // The plugin's describe() calls abort(): reaching this line at all shows it was not called.
    const std::string text = inspect_error("abi_mismatch");
    CHECK(text == broken("abi_mismatch").string() + ": plugin ABI version 99, host expects " +
                      std::to_string(zmpctl::kPluginAbiVersion) + "; rebuild the plugin against this zmpctl");
  }

  TEST_CASE("inspect refuses a plugin whose ABI info differs, naming both sides") {
    // Each of these plugins' describe() aborts: the refusal comes from the ABI info alone.
    const zmpctl_plugin_abi_info host = zmpctl::plugin_abi_info();
    const std::string host_sdk = "host is zmpctl SDK " + std::to_string(host.sdk_major) + "." +
                                 std::to_string(host.sdk_minor) + " (interface " + host.interface_hash + ")";
    const std::string rebuild = "; rebuild the plugin against this zmpctl";
    CHECK(inspect_error("abi_sdk_major") ==
          broken("abi_sdk_major").string() + ": incompatible with this host: plugin built against zmpctl SDK " +
              std::to_string(host.sdk_major + 1) + "." + std::to_string(host.sdk_minor) + " (interface " +
              host.interface_hash + "), " + host_sdk + rebuild);
    CHECK(inspect_error("abi_sdk_minor") ==
          broken("abi_sdk_minor").string() + ": incompatible with this host: plugin built against zmpctl SDK " +
              std::to_string(host.sdk_major) + "." + std::to_string(host.sdk_minor + 1) + " (interface " +
              host.interface_hash + "), " + host_sdk + rebuild);
    CHECK(inspect_error("abi_interface_hash") ==
          broken("abi_interface_hash").string() + ": incompatible with this host: plugin built against zmpctl SDK " +
              std::to_string(host.sdk_major) + "." + std::to_string(host.sdk_minor) +
              " (interface 0000000000000000), " + host_sdk + rebuild);
    CHECK(inspect_error("abi_abi_tag") == broken("abi_abi_tag").string() +
                                              ": incompatible with this host: plugin compiled for C++ ABI \"libc++ abi "
                                              "1 itanium 1002 x86_64\", host for \"" +
                                              host.abi_tag + "\"" + rebuild);
    std::size_t state_size = 0;
    for (std::uint32_t i = 0; i < host.type_count; ++i)
      if (std::string(host.types[i].name) == "State") state_size = host.types[i].size;
    REQUIRE(state_size == sizeof(zmpctl::State));
    const std::string align = " (align " + std::to_string(alignof(zmpctl::State)) + ")";
    CHECK(inspect_error("abi_type_size") == broken("abi_type_size").string() +
                                                ": incompatible with this host: State: plugin " +
                                                std::to_string(state_size + 8) + " bytes" + align + ", host " +
                                                std::to_string(state_size) + " bytes" + align + rebuild);
    // A real flag mismatch: libstdc++'s debug containers change the tag and BackendInfo's layout.
    const std::string debug = inspect_error("glibcxx_debug");
    CHECK_MESSAGE(contains(debug, "debug-containers"), debug);
    CHECK_MESSAGE(contains(debug, "BackendInfo: plugin "), debug);
    CHECK(inspect_error("old_sdk") ==
          broken("old_sdk").string() + ": missing symbol zmpctl_plugin_abi: built against a zmpctl SDK older than 1.0" +
              rebuild);
  }

  TEST_CASE("the interface hash is the SDK's, and the crossing types are listed as compiled") {
    // version.hpp is generated from the SDK headers (cmake/ZmpctlSdkVersion.cmake).
    CHECK(std::string(zmpctl::kSdkInterfaceHash).size() == 16);
    const zmpctl_plugin_abi_info host = zmpctl::plugin_abi_info();
    CHECK(host.info_size == sizeof(zmpctl_plugin_abi_info));
    bool found_backend_info = false;
    for (std::uint32_t i = 0; i < host.type_count; ++i)
      if (std::string(host.types[i].name) == "BackendInfo") {
        found_backend_info = true;
        CHECK(host.types[i].size == sizeof(zmpctl::BackendInfo));
      }
    CHECK(found_backend_info);
  }

  TEST_CASE("inspect refuses a descriptor of another layout") {
    CHECK(inspect_error("descriptor_abi") == broken("descriptor_abi").string() + ": descriptor abi_version " +
                                                 std::to_string(zmpctl::kPluginAbiVersion + 1) + ", host expects " +
                                                 std::to_string(zmpctl::kPluginAbiVersion) +
                                                 "; rebuild the plugin against this zmpctl");
    CHECK(inspect_error("descriptor_size") ==
          broken("descriptor_size").string() + ": descriptor size 24 bytes, host expects " +
              std::to_string(sizeof(zmpctl_plugin_descriptor)) + "; rebuild the plugin against this zmpctl");
  }

  TEST_CASE("inspect refuses bad descriptor contents") {
    CHECK(contains(inspect_error("bad_schema"), "params_schema is not valid JSON: "));
    CHECK(contains(inspect_error("schema_not_object"), "params_schema must be a JSON object, found array"));
    CHECK(contains(inspect_error("invalid_schema"), "params_schema is not a valid JSON Schema: "));
    const std::string kind = inspect_error("unknown_kind");
    CHECK(contains(kind, "plugin \"unknown_kind\" has unknown kind \"controller\""));
    CHECK(contains(kind, "expected backend, estimator, law or interpolator"));
    CHECK(contains(inspect_error("bad_capabilities"),
                   "capabilities must be a JSON array of strings, found [\"torque\",2]"));
  }

  TEST_CASE("every loader message names the file, starts lowercase and has no trailing period") {
    for (const auto& [name, fact] : kBrokenFiles) {
      CAPTURE(name);
      const std::string text = inspect_error(name);
      CHECK_MESSAGE(text.rfind(broken(name).string() + ": ", 0) == 0, text);
      CHECK_MESSAGE(contains(text, fact), text);
      const std::string reason = text.substr(broken(name).string().size() + 2);
      REQUIRE_FALSE(reason.empty());
      CHECK_MESSAGE(!std::isupper(static_cast<unsigned char>(reason[0])), text);
      CHECK_MESSAGE(text.back() != '.', text);
    }
  }

  // ---- PluginRegistry -------------------------------------------------------------------------

  TEST_CASE("a registry over the broken plugins lists the good ones and reports every broken file") {
    const PluginRegistry registry({broken_dir()});
    CHECK(registry.search_path() == std::vector<fs::path>{broken_dir()});

    std::vector<std::string> names;
    for (const auto& p : registry.plugins()) names.push_back(p.name);
    // ctor_throws passes the handshake; it only fails when an object is made.
    CHECK(names == std::vector<std::string>{"ctor_throws", "test_ok"});

    const auto& problems = registry.problems();
    CHECK(problems.size() == kBrokenFiles.size());
    for (const auto& [name, fact] : kBrokenFiles) {
      CAPTURE(name);
      const std::string prefix = broken(name).string() + ": ";
      const auto matching = std::count_if(problems.begin(), problems.end(), [&](const std::string& p) {
        return p.rfind(prefix, 0) == 0 && contains(p, fact);
      });
      CHECK(matching == 1);
    }
    for (const auto& problem : problems) {
      CHECK_MESSAGE(problem.find('\n') == std::string::npos, problem);  // one line each
      CHECK_MESSAGE(!contains(problem, "ignored"), problem);            // name pattern zmpctl_*.so only
    }
  }

  TEST_CASE("a registry reports a missing directory and carries on") {
    const fs::path missing = broken_dir() / "no_such_dir";
    const PluginRegistry registry({missing, broken_dir()});
    REQUIRE_FALSE(registry.problems().empty());
    CHECK(registry.problems().front() == missing.string() + ": plugin directory does not exist");
    CHECK(registry.plugins().size() == 2);
  }

  TEST_CASE("the first plugin of a name on the search path wins") {
    const fs::path other = zmpctl::test::temp_dir("plugin_shadow");
    const fs::path copy = other / "zmpctl_test_ok_copy.so";
    fs::copy_file(broken("test_ok"), copy);

    SUBCASE("broken dir first") {
      const PluginRegistry registry({broken_dir(), other});
      CHECK(registry.find("law", "test_ok", "", "").path == broken("test_ok"));
      const auto& problems = registry.problems();
      const auto shadowed = std::find_if(problems.begin(), problems.end(),
                                         [&](const std::string& p) { return p.rfind(copy.string() + ": ", 0) == 0; });
      REQUIRE(shadowed != problems.end());
      CHECK(*shadowed == copy.string() + ": plugin \"test_ok\" shadowed by " + broken("test_ok").string());
    }
    SUBCASE("copy first") {
      const PluginRegistry registry({other, broken_dir()});
      CHECK(registry.find("law", "test_ok", "", "").path == copy);
      CHECK(std::count_if(registry.problems().begin(), registry.problems().end(), [&](const std::string& p) {
              return p == broken("test_ok").string() + ": plugin \"test_ok\" shadowed by " + copy.string();
            }) == 1);
    }
  }

  TEST_CASE("find reports an unknown plugin with where, what and a did-you-mean") {
    const PluginRegistry registry({broken_dir()});
    CHECK(registry.find("law", "test_ok", "robot.json", "/laws/0").path == broken("test_ok"));

    auto issue_of = [&](const std::string& kind, const std::string& name) {
      try {
        registry.find(kind, name, "robot.json", "/laws/0/plugin");
      } catch (const ConfigError& e) {
        REQUIRE(e.issues().size() == 1);
        return e.issues().front();
      }
      FAIL("find(" << kind << ", " << name << ") did not throw");
      return ConfigIssue{};
    };

    SUBCASE("close to a known name") {
      const ConfigIssue issue = issue_of("law", "test_okk");
      CHECK(issue.file == "robot.json");
      CHECK(issue.pointer == "/laws/0/plugin");
      CHECK(issue.message == "unknown law plugin \"test_okk\"");
      CHECK(contains(issue.expected, "test_ok"));
      CHECK(contains(issue.expected, "ctor_throws"));
      CHECK(issue.found == "test_okk");
      CHECK(issue.hint == "did you mean \"test_ok\"?");
    }
    SUBCASE("nothing close") {
      const ConfigIssue issue = issue_of("law", "qqqq");
      CHECK(issue.message == "unknown law plugin \"qqqq\"");
      CHECK(issue.hint == "run `zmpctl plugins` to list what is installed");
    }
    SUBCASE("a plugin of another kind") {
      const ConfigIssue issue = issue_of("backend", "test_ok");
      CHECK(issue.message == "plugin \"test_ok\" is a law, not a backend");
      CHECK(contains(issue.expected, "none"));
      CHECK(contains(issue.found, broken("test_ok").string()));
    }
  }

  // ---- validate_params ------------------------------------------------------------------------

  TEST_CASE("validate_params reports a wrong type with its JSON pointer") {
    const auto issues = param_issues(test_ok(), {{"kp", "fast"}});
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "robot.json");
    CHECK(issues[0].pointer == "/laws/0/params/kp");
    CHECK(issues[0].message == "wrong type");
    CHECK(issues[0].expected == "number");
    CHECK(issues[0].found == "string \"fast\"");
  }

  TEST_CASE("validate_params reports values out of range") {
    SUBCASE("minimum") {
      const auto issues = param_issues(test_ok(), {{"kp", -1}});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].pointer == "/laws/0/params/kp");
      CHECK(issues[0].message == "out of range");
      CHECK(issues[0].expected == ">= 0");
      CHECK(issues[0].found == "-1");
    }
    SUBCASE("maximum") {
      const auto issues = param_issues(test_ok(), {{"kd", 100.5}});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].expected == "<= 100");
      CHECK(issues[0].found == "100.5");
    }
    SUBCASE("exclusive minimum, nested") {
      const auto issues = param_issues(test_ok(), {{"limits", {{"tau_max_nm", 0}}}});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].pointer == "/laws/0/params/limits/tau_max_nm");
      CHECK(issues[0].expected == "> 0");
    }
    SUBCASE("enum") {
      const auto issues = param_issues(test_ok(), {{"mode", "speed"}});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].pointer == "/laws/0/params/mode");
      CHECK(issues[0].message == "not one of the allowed values");
      CHECK(issues[0].expected == "\"torque\" | \"position\"");
      CHECK(issues[0].found == "\"speed\"");
    }
  }

  TEST_CASE("validate_params reports unknown keys with a did-you-mean") {
    SUBCASE("top level") {
      const auto issues = param_issues(test_ok(), {{"kpp", 2}});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].pointer == "/laws/0/params/kpp");
      CHECK(issues[0].message == "unknown key \"kpp\"");
      CHECK(issues[0].found == "kpp");
      CHECK(contains(issues[0].expected, "kp"));
      CHECK(issues[0].hint == "did you mean \"kp\"?");
    }
    SUBCASE("nested") {
      const auto issues = param_issues(test_ok(), {{"limits", {{"tau_max", 2}}}});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].pointer == "/laws/0/params/limits/tau_max");
      CHECK(issues[0].hint == "did you mean \"tau_max_nm\"?");
    }
    SUBCASE("several unknown keys, each reported; no suggestion when nothing is close") {
      const auto issues = param_issues(test_ok(), {{"kpp", 2}, {"zzzzzz", 1}});
      REQUIRE(issues.size() == 2);
      std::set<std::string> pointers;
      for (const auto& i : issues) pointers.insert(i.pointer);
      CHECK(pointers == std::set<std::string>{"/laws/0/params/kpp", "/laws/0/params/zzzzzz"});
      for (const auto& i : issues) {
        if (i.found == "zzzzzz") CHECK(i.hint.empty());
      }
    }
  }

  TEST_CASE("validate_params reports all errors at once, each with its JSON pointer") {
    const json params = {{"kp", "x"},
                         {"kd", -1},
                         {"kpp", 2},
                         {"gains", {1, "a", 3}},
                         {"labels", {{"a/b", 5}, {"0", "fine"}, {"tilde~", false}}}};
    std::vector<ConfigIssue> issues;
    std::string what;
    try {
      PluginRegistry::validate_params(test_ok(), params, "robot.json", "/laws/0");
      FAIL("accepted");
    } catch (const ConfigError& e) {
      issues = e.issues();
      what = e.what();
    }
    std::set<std::string> pointers;
    for (const auto& i : issues) pointers.insert(i.pointer);
    // No summary noise ("failed to validate against schema associated with property ...").
    CHECK(issues.size() == 6);
    CHECK(pointers == std::set<std::string>{
                          "/laws/0/params/kp",
                          "/laws/0/params/kd",
                          "/laws/0/params/kpp",
                          "/laws/0/params/gains/1",
                          "/laws/0/params/labels/a~1b",  // RFC 6901 escapes
                          "/laws/0/params/labels/tilde~0",
                      });
    for (const auto& p : pointers) CHECK_MESSAGE(contains(what, "robot.json: " + p + ": "), what);
    for (const auto& i : issues) {
      CHECK_MESSAGE(!i.message.empty(), i.format());
      CHECK_MESSAGE(i.message.back() != '.', i.format());
      CHECK_MESSAGE(!std::isupper(static_cast<unsigned char>(i.message[0])), i.format());
    }
  }

  TEST_CASE("validate_params fills top-level defaults") {
    const json defaults = {{"kp", 1}, {"kd", 0.1}, {"mode", "torque"}};
    CHECK(PluginRegistry::validate_params(test_ok(), json::object(), "f", "/p") == defaults);
    CHECK(PluginRegistry::validate_params(test_ok(), json(), "f", "/p") == defaults);  // null
    const json given = {{"kp", 3}, {"limits", {{"tau_max_nm", 5}}}};
    const json filled = PluginRegistry::validate_params(test_ok(), given, "f", "/p");
    CHECK(filled == json{{"kp", 3}, {"kd", 0.1}, {"mode", "torque"}, {"limits", {{"tau_max_nm", 5}}}});
  }

  TEST_CASE("validate_params refuses params that are not an object") {
    const auto issues = param_issues(test_ok(), json::array({1, 2}));
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].pointer == "/laws/0/params");
    CHECK(contains(issues[0].message, "must be an object"));
    CHECK(issues[0].found == "array");
  }

  TEST_CASE("validate_params handles required keys, integers and $ref") {
    PluginInfo info;
    info.path = "synthetic.so";
    info.name = "synthetic";
    info.kind = "law";
    info.params_schema = json::parse(R"({
    "type": "object",
    "definitions": {"gain": {"type": "number", "minimum": 0}},
    "required": ["mass_kg"],
    "properties": {
      "mass_kg": {"type": "number"},
      "count": {"type": "integer"},
      "kp": {"$ref": "#/definitions/gain"}
    }
  })");
    SUBCASE("missing required key") {
      const auto issues = param_issues(info, json::object());
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].pointer == "/laws/0/params");
      CHECK(issues[0].message == "missing required key \"mass_kg\"");
    }
    SUBCASE("integer") {
      const auto issues = param_issues(info, {{"mass_kg", 2}, {"count", 1.5}});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].pointer == "/laws/0/params/count");
      CHECK(issues[0].expected == "integer");
      CHECK(issues[0].found == "number 1.5");
      CHECK_NOTHROW(PluginRegistry::validate_params(info, {{"mass_kg", 2}, {"count", 3}}, "f", "/p"));
    }
    SUBCASE("$ref") {
      const auto issues = param_issues(info, {{"mass_kg", 2}, {"kp", -3}});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].pointer == "/laws/0/params/kp");
      CHECK(issues[0].expected == ">= 0");
    }
    SUBCASE("a schema valijson rejects is the plugin's fault") {
      info.params_schema = json::parse(R"({"properties": {"kp": {"type": "fast"}}})");
      CHECK_THROWS_AS(PluginRegistry::validate_params(info, json::object(), "f", "/p"), PluginError);
    }
  }

  // ---- create ---------------------------------------------------------------------------------

  TEST_CASE("create passes validated parameters with defaults to the plugin") {
    const PluginRegistry registry({broken_dir()});
    SUBCASE("explicit kp") {
      auto law = registry.create<ControlLaw>("test_ok", {{"kp", 2.0}}, "robot.json", "/laws/0");
      REQUIRE(law);
      // The oracle: τ = −kp·θ − kd·θ' with kp = 2 given and kd = 0.1 from the schema default.
      CHECK(update_torque(*law, 0.5, 0.2) == doctest::Approx(-2.0 * 0.5 - 0.1 * 0.2));
      TestOkProbe probe(broken("test_ok"));
      CHECK(probe.last_params() == json{{"kp", 2.0}, {"kd", 0.1}, {"mode", "torque"}});
    }
    SUBCASE("all defaults, from an explicit file (--plugin FILE)") {
      const PluginInfo info = PluginRegistry::inspect(broken("test_ok"));
      zmpctl::PluginDeleter deleter;
      void* raw = PluginRegistry::create_raw(info, json(), "robot.json", "/laws/0", deleter);
      zmpctl::PluginPtr<ControlLaw> law(static_cast<ControlLaw*>(raw), std::move(deleter));
      REQUIRE(law);
      CHECK(static_cast<bool>(law.get_deleter().destroy));
      CHECK(static_cast<bool>(law.get_deleter().library));
      CHECK(update_torque(*law, 0.5, 0.0) == doctest::Approx(-0.5));
    }
    SUBCASE("objects of one library share one handle") {
      auto a = registry.create<ControlLaw>("test_ok", {}, "robot.json", "/laws/0");
      auto b = registry.create<ControlLaw>("test_ok", {}, "robot.json", "/laws/1");
      CHECK(a.get_deleter().library == b.get_deleter().library);
      TestOkProbe probe(broken("test_ok"));
      CHECK(probe.live_objects() == 2);
    }
  }

  TEST_CASE("create refuses invalid parameters before the plugin sees them") {
    const PluginRegistry registry({broken_dir()});
    auto witness = registry.create<ControlLaw>("test_ok", {}, "robot.json", "/laws/0");
    TestOkProbe probe(broken("test_ok"));
    REQUIRE(probe.live_objects() == 1);
    CHECK_THROWS_AS(registry.create<ControlLaw>("test_ok", {{"kp", -1}}, "robot.json", "/laws/1"), ConfigError);
    CHECK(probe.live_objects() == 1);
    CHECK_THROWS_AS(registry.create<ControlLaw>("test_okk", {}, "robot.json", "/laws/1"), ConfigError);
  }

  TEST_CASE("create reports a constructor that throws, with the plugin's message") {
    const PluginRegistry registry({broken_dir()});
    try {
      (void)registry.create<ControlLaw>("ctor_throws", {}, "robot.json", "/laws/0");
      FAIL("no exception");
    } catch (const PluginError& e) {
      CHECK(std::string(e.what()) == "ctor_throws (" + broken("ctor_throws").string() +
                                         "): constructor failed: deliberate failure in constructor");
    }
  }

  TEST_CASE("an object keeps its library loaded after the registry is gone, and only that long") {
    // The sanitizer runs keep every library mapped (ZMPCTL_KEEP_PLUGINS_MAPPED, plugin_loader.cpp):
    // this case is about unloading, so it loads without that setting.
    const char* keep = std::getenv("ZMPCTL_KEEP_PLUGINS_MAPPED");
    const std::string kept = keep ? keep : "";
    ::unsetenv("ZMPCTL_KEEP_PLUGINS_MAPPED");
    struct Restore {
      std::string value;
      ~Restore() {
        if (!value.empty()) ::setenv("ZMPCTL_KEEP_PLUGINS_MAPPED", value.c_str(), 1);
      }
    } restore{kept};
    const fs::path lib = fs::canonical(broken("test_ok"));
    REQUIRE_MESSAGE(!is_mapped(lib), "another test still holds test_ok");

    zmpctl::PluginPtr<ControlLaw> law;
    {
      const PluginRegistry registry({broken_dir()});
      CHECK_FALSE(is_mapped(lib));  // scanning leaves nothing mapped
      law = registry.create<ControlLaw>("test_ok", {{"kp", 3.0}}, "robot.json", "/laws/0");
    }
    REQUIRE(law);
    CHECK(is_mapped(lib));
    CHECK(update_torque(*law, 1.0, 0.0) == doctest::Approx(-3.0));  // its code is still there
    {
      TestOkProbe probe(lib);  // pins the library so that the count can be read after destroy
      CHECK(probe.live_objects() == 1);
      law.reset();
      CHECK(probe.live_objects() == 0);  // destroy ran
    }
    CHECK_FALSE(is_mapped(lib));  // and the last reference unloaded it
  }

  // ---- search path ----------------------------------------------------------------------------

  TEST_CASE("default_search_path: ZMPCTL_PLUGIN_PATH first, then <exe>/../lib/zmpctl, then <exe>") {
    const fs::path exe_dir = fs::canonical("/proc/self/exe").parent_path();
    const fs::path lib_dir = (exe_dir / ".." / "lib" / "zmpctl").lexically_normal();
    const fs::path a = zmpctl::test::temp_dir("plugin_path_a");
    const fs::path b = zmpctl::test::temp_dir("plugin_path_b");
    const fs::path missing = a / "does_not_exist";

    auto position = [](const std::vector<fs::path>& path, const fs::path& dir) {
      std::error_code ec;
      return std::find_if(path.begin(), path.end(), [&](const fs::path& p) { return fs::equivalent(p, dir, ec); }) -
             path.begin();
    };

    SUBCASE("with ZMPCTL_PLUGIN_PATH") {
      const std::string value = a.string() + ":" + missing.string() + "::" + b.string() + ":" + a.string();
      ScopedEnv env("ZMPCTL_PLUGIN_PATH", value.c_str());
      const auto path = PluginRegistry::default_search_path();
      REQUIRE(path.size() >= 3);
      CHECK(path[0] == a);
      CHECK(path[1] == b);
      CHECK(std::count(path.begin(), path.end(), a) == 1);                // no duplicates
      CHECK(std::find(path.begin(), path.end(), missing) == path.end());  // existing dirs only
      const auto exe_at = position(path, exe_dir);
      CHECK(exe_at < static_cast<std::ptrdiff_t>(path.size()));
      CHECK(exe_at == static_cast<std::ptrdiff_t>(path.size()) - 1);
      if (fs::is_directory(lib_dir)) CHECK(position(path, lib_dir) == exe_at - 1);
    }
    SUBCASE("without") {
      ScopedEnv env("ZMPCTL_PLUGIN_PATH", nullptr);
      const auto path = PluginRegistry::default_search_path();
      REQUIRE_FALSE(path.empty());
      CHECK(fs::equivalent(path.back(), exe_dir));
      if (fs::is_directory(lib_dir)) {
        REQUIRE(path.size() == 2);
        CHECK(fs::equivalent(path.front(), lib_dir));
      } else {
        CHECK(path.size() == 1);
      }
    }
  }

}  // TEST_SUITE
