#pragma once
// Helpers of the analyze suite: load a shipped scenario (optionally with its robot replaced or
// edited), analyse it, and pick numbers out of analysis.json.
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <complex>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/analyze/analysis.hpp"
#include "zmpctl/host/scenario.hpp"

namespace zmpctl::test {

/// A JSON file of the source tree, by its path relative to the root.
inline nlohmann::json read_source_json(const std::string& relative) {
  std::ifstream in(source_path(relative));
  return nlohmann::json::parse(in);
}

/// The scenario configs/scenarios/<name>, with --set lines and an optional edit of the robot.
inline Scenario scenario(const std::string& name, std::vector<std::string> set = {},
                         const std::function<void(nlohmann::json& robot)>& edit_robot = {}) {
  const std::string file = source_path("configs/scenarios/" + name).string();
  nlohmann::json doc = read_source_json("configs/scenarios/" + name);
  if (edit_robot) {
    nlohmann::json robot = read_source_json("configs/scenarios/" + doc.at("robot").get<std::string>());
    edit_robot(robot);
    doc["robot"] = robot;
  }
  LoadOptions lo;
  lo.set = std::move(set);
  return load_scenario_json(doc, file, lo);
}

inline nlohmann::json analyse(const Scenario& s, const std::string& phase = "",
                              std::optional<analyze::DesignSpec> design = std::nullopt) {
  analyze::AnalyzeOptions o;
  o.phase = phase;
  o.design = std::move(design);
  return analyze::analyze_scenario(s, registry(), o).json;
}

inline nlohmann::json phase_of(const nlohmann::json& analysis, const std::string& phase) {
  for (const auto& p : analysis.at("phases"))
    if (p.at("phase") == phase) return p;
  FAIL("no phase " << phase);
  return {};
}

inline nlohmann::json op_of(const nlohmann::json& phase, const std::string& name) {
  for (const auto& o : phase.at("operating_points"))
    if (o.at("name") == name) return o;
  FAIL("no operating point " << name);
  return {};
}

inline std::vector<std::complex<double>> poles(const nlohmann::json& op, const char* key = "poles_continuous") {
  std::vector<std::complex<double>> out;
  for (const auto& p : op.at(key)) out.emplace_back(p.at("re").get<double>(), p.at("im").get<double>());
  return out;
}

/// Each expected pole matched by a computed one within @p rel (relative to |expected|).
inline void check_poles(const std::vector<std::complex<double>>& got, const std::vector<std::complex<double>>& want,
                        double rel) {
  REQUIRE(got.size() >= want.size());
  for (const auto& w : want) {
    double best = 1e300;
    for (const auto& g : got) best = std::min(best, std::abs(g - w));
    INFO("expected pole " << w.real() << (w.imag() >= 0 ? "+" : "") << w.imag() << "j, nearest at distance " << best);
    CHECK(best <= rel * std::abs(w));
  }
}

}  // namespace zmpctl::test
