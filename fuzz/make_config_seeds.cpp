// Writes the seed corpus of fuzz_config into argv[1]: every shipped scenario as it is, the
// same with its robot inlined (so that mutations reach the robot reader without a file), and
// with a few --set overrides in front (the input format of fuzz_config.cpp).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: make_config_seeds OUT_DIR CONFIGS_DIR\n";
    return 2;
  }
  const fs::path out = argv[1], configs = argv[2];
  fs::create_directories(out);
  int n = 0;
  for (const auto& e : fs::directory_iterator(configs / "scenarios")) {
    if (e.path().extension() != ".json") continue;
    const std::string text = read(e.path());
    const std::string stem = e.path().stem().string();
    write(out / (stem + ".json"), text);
    write(out / (stem + "_set.json"),
          "--set run.duration_s=2\n--set environment.slope_rad=0.1\n--set backends.ode.physics_step_s=0.0001\n" + text);
    try {
      nlohmann::json doc = nlohmann::json::parse(text);
      if (doc.contains("robot") && doc["robot"].is_string()) {
        doc["robot"] = nlohmann::json::parse(read(e.path().parent_path() / doc["robot"].get<std::string>()));
        write(out / (stem + "_inline.json"), doc.dump(1));
        ++n;
      }
    } catch (const std::exception& ex) {
      std::cerr << e.path() << ": " << ex.what() << '\n';
      return 1;
    }
    n += 2;
  }
  std::cout << n << " seeds in " << out.string() << '\n';
  return n > 0 ? 0 : 1;
}
