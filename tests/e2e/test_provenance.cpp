// Provenance: summary.json (and, through the same function, sweep.json and comparison.json)
// says which build, command line, host and config made it (host/provenance.hpp).
#include <doctest/doctest.h>
#include <unistd.h>

#include <array>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "zmpctl/host/provenance.hpp"

using namespace zmpctl;

namespace {

nlohmann::json short_run(const std::filesystem::path& out, const std::string& slope) {
  const std::vector<std::string> argv{test::zmpctl_bin(),    "run",   test::scenario_path("balance.json"), "--set",
                                      "run.duration_s=0.05", "--set", "environment.slope_rad=" + slope,    "--out",
                                      out.string()};
  std::string output;
  REQUIRE(test::run_argv(argv, &output) == 0);
  return test::read_json(out / "summary.json");
}

}  // namespace

TEST_CASE("provenance: summary.json names the commit, the command line, the host and the config's hash") {
  const auto dir = test::temp_dir("provenance");
  const nlohmann::json a = short_run(dir / "a", "0.1"), a2 = short_run(dir / "a2", "0.1");
  const nlohmann::json b = short_run(dir / "b", "0.2");
  REQUIRE(a.contains("provenance"));
  const nlohmann::json& p = a["provenance"];
  CHECK(p["zmpctl_version"].get<std::string>().size() >= 5);
  // The commit, against git itself (when the sources are a git checkout, as in CI's clone).
  std::string head;
  if (test::run_command("git -C '" + test::source_path("").string() + "' rev-parse HEAD 2>/dev/null", &head) == 0 &&
      head.size() >= 40) {
    CHECK(p["git_commit"].get<std::string>().rfind(head.substr(0, 40), 0) == 0);
  } else {
    CHECK(p["git_commit"] == "unknown");
  }
  const std::string line = p["command_line"];
  CHECK(line.find(" run ") != std::string::npos);
  CHECK(line.find("environment.slope_rad=0.1") != std::string::npos);
  std::array<char, 256> host{};
  REQUIRE(gethostname(host.data(), host.size() - 1) == 0);
  CHECK(p["host"] == std::string(host.data()));
  // The hash follows the resolved config: equal configs hash equal, another slope differently,
  // and it is the FNV-1a 64 of config.resolved.json's compact form.
  CHECK(p["config_hash"] == a2["provenance"]["config_hash"]);
  CHECK(p["config_hash"] != b["provenance"]["config_hash"]);
  CHECK(p["config_hash"] == config_hash(test::read_json(dir / "a" / "config.resolved.json")));
}

TEST_CASE("provenance: config_hash is FNV-1a 64 of the compact dump") {
  auto fnv1a64 = [](const std::string& bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;  // offset basis; prime 0x100000001b3
    for (unsigned char c : bytes) {
      h ^= c;
      h *= 0x100000001b3ull;
    }
    return h;
  };
  // The reference implementation here is held to the published FNV-1a 64 test vectors first.
  CHECK(fnv1a64("") == 0xcbf29ce484222325ull);
  CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cull);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64("{\"a\":1}")));
  CHECK(config_hash(nlohmann::json{{"a", 1}}) == std::string("fnv1a64:") + hex);
  CHECK(config_hash(nlohmann::json("a")) != config_hash(nlohmann::json("b")));
}
