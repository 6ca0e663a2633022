#pragma once
// Shared by the plugin unit tests: a plugin's params_schema is a real JSON Schema (draft 7)
// of an object with additionalProperties false, and every property declares its type,
// bounds, a default and a description.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "test_support.hpp"

namespace zmpctl::test {

inline void check_schema_properties(const nlohmann::json& schema, const std::string& where) {
  INFO(where);
  REQUIRE(schema.is_object());
  CHECK(schema.value("type", "") == "object");
  REQUIRE(schema.contains("additionalProperties"));
  CHECK(schema["additionalProperties"] == false);
  REQUIRE(schema.contains("properties"));
  for (const auto& [key, prop] : schema["properties"].items()) {
    INFO(where << "/" << key);
    REQUIRE(prop.is_object());
    CHECK(prop.contains("type"));
    CHECK(prop.contains("default"));
    CHECK(prop.contains("description"));
    CHECK(prop.value("description", "").size() > 10);
    const std::string type = prop.value("type", "");
    if (type == "number" || type == "integer") {
      CHECK((prop.contains("minimum") || prop.contains("exclusiveMinimum")));
      CHECK((prop.contains("maximum") || prop.contains("exclusiveMaximum")));
    } else if (type == "string") {
      CHECK(prop.contains("maxLength"));
    } else if (type == "array") {
      CHECK(prop.contains("maxItems"));
      const auto& items = prop["items"];
      if (items.contains("oneOf")) {
        for (std::size_t i = 0; i < items["oneOf"].size(); ++i)
          check_schema_properties(items["oneOf"][i], where + "/" + key + "/oneOf/" + std::to_string(i));
      }
    } else if (type == "object") {
      check_schema_properties(prop, where + "/" + key);
    }
  }
}

/// The registry's entry for plugin @p name; checks kind and the schema.
inline const PluginInfo& check_plugin_descriptor(const std::string& name, const std::string& kind) {
  const PluginInfo* found = nullptr;
  for (const auto& p : registry().plugins())
    if (p.name == name) found = &p;
  INFO("plugin " << name << "; registry problems: " << registry().problems().size());
  REQUIRE(found != nullptr);
  CHECK(found->kind == kind);
  CHECK(!found->version.empty());
  CHECK(!found->summary.empty());
  check_schema_properties(found->params_schema, name);
  return *found;
}

}  // namespace zmpctl::test
