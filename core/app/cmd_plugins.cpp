#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/host/plugin_loader.hpp"

namespace zmpctl::app {

namespace {

/// The environment keys a backend honours (its describe(), from an instance made with its default
/// parameters; the instance is never loaded, so nothing outside the process is touched). Empty for
/// other kinds, or if the backend cannot be made with its defaults.
std::vector<std::string> honoured_keys(const PluginRegistry& registry, const PluginInfo& p) {
  if (p.kind != "backend") return {};
  try {
    return registry.create<Backend>(p.name, nlohmann::json::object(), "zmpctl plugins", "/backends/" + p.name)
        ->describe()
        .honoured;
  } catch (const std::exception&) {
    return {};
  }
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

}  // namespace

int cmd_plugins(bool json, const std::string& schemas_dir) {
  const PluginRegistry registry;
  if (!schemas_dir.empty()) {
    // One file per plugin, <name>.schema.json: the parameter schema the host validates against.
    std::error_code ec;
    std::filesystem::create_directories(schemas_dir, ec);
    if (ec || !std::filesystem::is_directory(schemas_dir)) {
      std::cerr << "error: " << schemas_dir << ": cannot create the folder for the schemas (" << ec.message() << ")\n";
      return 2;
    }
    for (const auto& p : registry.plugins()) {
      const auto path = std::filesystem::path(schemas_dir) / (p.name + ".schema.json");
      std::ofstream out(path);
      out << p.params_schema.dump(2) << '\n';
      if (!out) {
        std::cerr << "error: " << path.string() << ": cannot write the schema\n";
        return 2;
      }
    }
    std::cout << "wrote " << registry.plugins().size() << " schemas to " << schemas_dir << '\n';
    return 0;
  }
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : registry.plugins())
      out.push_back({{"name", p.name},
                     {"kind", p.kind},
                     {"version", p.version},
                     {"summary", p.summary},
                     {"path", p.path.string()},
                     {"capabilities", p.capabilities},
                     {"honoured", honoured_keys(registry, p)},
                     {"params_schema", p.params_schema}});
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  } else {
    std::cout << "search path:";
    for (const auto& d : registry.search_path()) std::cout << ' ' << d.string();
    std::cout << '\n';
    for (const auto& p : registry.plugins()) {
      std::cout << p.kind << "  " << p.name << "  " << p.version << "  — " << p.summary << "\n    " << p.path.string()
                << '\n';
      if (!p.capabilities.empty()) std::cout << "    capabilities: " << joined(p.capabilities) << '\n';
      const std::vector<std::string> honoured = honoured_keys(registry, p);
      if (!honoured.empty()) std::cout << "    honours environment: " << joined(honoured) << '\n';
      if (p.params_schema.contains("properties"))
        for (auto it = p.params_schema["properties"].begin(); it != p.params_schema["properties"].end(); ++it) {
          std::cout << "    " << it.key();
          if (it.value().contains("type")) std::cout << " (" << it.value()["type"].dump() << ")";
          if (it.value().contains("default")) std::cout << " default " << it.value()["default"].dump();
          if (it.value().contains("description")) std::cout << ": " << it.value()["description"].get<std::string>();
          std::cout << '\n';
        }
    }
  }
  for (const auto& problem : registry.problems()) std::cerr << "warning: " << problem << '\n';
  return 0;
}

}  // namespace zmpctl::app
