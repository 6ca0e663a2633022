#include <iostream>

#include "commands.hpp"
#include "zmpctl/plugin_loader.hpp"

namespace zmpctl::app {

int cmd_plugins(bool json) {
  const PluginRegistry registry;
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : registry.plugins())
      out.push_back({{"name", p.name}, {"kind", p.kind}, {"version", p.version}, {"summary", p.summary},
                     {"path", p.path.string()}, {"capabilities", p.capabilities}, {"params_schema", p.params_schema}});
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  } else {
    std::cout << "search path:";
    for (const auto& d : registry.search_path()) std::cout << ' ' << d.string();
    std::cout << '\n';
    for (const auto& p : registry.plugins()) {
      std::cout << p.kind << "  " << p.name << "  " << p.version << "  — " << p.summary << "\n    " << p.path.string()
                << '\n';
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
