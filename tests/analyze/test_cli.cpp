// `zmpctl analyze` on every shipped scenario: exit 0, analysis.json lists every phase, each
// either linearised (with poles) or with the reason it is not; figures and data files written.
#include <fstream>

#include "analyze_helpers.hpp"

using namespace zmpctl::test;

TEST_CASE("zmpctl analyze runs on every shipped scenario and reports every phase") {
  for (const auto& entry : std::filesystem::directory_iterator(source_path("configs/scenarios"))) {
    if (entry.path().extension() != ".json") continue;
    INFO(entry.path().filename().string());
    const auto dir = temp_dir("analyze_cli_" + entry.path().stem().string());
    std::string output;
    const int rc = run_command(
        std::string(ZMPCTL_BINARY_DIR) + "/bin/zmpctl analyze " + entry.path().string() + " --out " + dir.string(),
        &output);
    INFO(output);
    REQUIRE(rc == 0);
    std::ifstream in(dir / "analysis.json");
    const nlohmann::json a = nlohmann::json::parse(in);
    const nlohmann::json doc = read_json("configs/scenarios/" + entry.path().filename().string());
    CHECK(a.at("phases").size() == doc.at("phases").size());
    for (const auto& p : a.at("phases")) {
      INFO(p.at("phase").get<std::string>());
      if (p.at("linearised").get<bool>()) {
        CHECK(!p.at("operating_points").back().at("poles_continuous").empty());
        CHECK(std::filesystem::exists(dir / (p.at("phase").get<std::string>() + "_response.dat")));
      } else {
        CHECK(!p.at("reason").get<std::string>().empty());
      }
    }
  }
}

TEST_CASE("zmpctl analyze: bad input exits 2 with a message") {
  std::string out;
  CHECK(run_command(std::string(ZMPCTL_BINARY_DIR) + "/bin/zmpctl analyze " +
                        source_path("configs/scenarios/balance.json").string() + " --phase nope --out " +
                        temp_dir("analyze_bad").string(),
                    &out) == 2);
  CHECK(out.find("unknown phase") != std::string::npos);
  CHECK(run_command(std::string(ZMPCTL_BINARY_DIR) + "/bin/zmpctl analyze " +
                        source_path("configs/scenarios/balance.json").string() + " --design poles=-1,zz --out " +
                        temp_dir("analyze_bad2").string(),
                    &out) == 2);
  CHECK(out.find("bad pole") != std::string::npos);
}
