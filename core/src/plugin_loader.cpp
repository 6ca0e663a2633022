// Host side of the plugin ABI (plugin.hpp): Boost.DLL for loading, valijson for parameters.
//
// Library handles. Every load goes through one process-wide cache, canonical path →
// weak_ptr<boost::dll::shared_library>. inspect() holds its handle only while it reads the
// descriptor, so scanning a directory leaves nothing mapped; create_raw() loads the file again
// (re-running the handshake, in case the file was replaced since it was inspected) and hands
// the shared_ptr to the object's deleter. All objects made from one file therefore share one
// handle, and the library stays mapped exactly as long as some object (or a concurrent
// inspect) holds it, independently of any PluginRegistry. The cache holds weak references
// only, and is leaked on purpose so that objects destroyed during static destruction are safe.
#include "zmpctl/host/plugin_loader.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
// GCC 12 reports a false -Wmaybe-uninitialized inside <regex> (which valijson uses) when
// building with -fsanitize (ZMPCTL_SANITIZE); the location is in these headers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <regex>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>
#pragma GCC diagnostic pop

#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <string_view>
#include <system_error>
#include <utility>

#include "zmpctl/backend.hpp"
#include "zmpctl/plugin.hpp"

namespace zmpctl {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Library = boost::dll::shared_library;
using AbiVersionFn = std::uint32_t();
using AbiInfoFn = const zmpctl_plugin_abi_info*();
using DescribeFn = const zmpctl_plugin_descriptor*();
using CreateFn = void*(const char*, char*, std::size_t);
using DestroyFn = void(void*);

constexpr const char* kSymAbiVersion = "zmpctl_plugin_abi_version";
constexpr const char* kSymAbiInfo = "zmpctl_plugin_abi";
constexpr const char* kSymDescribe = "zmpctl_plugin_describe";
constexpr const char* kSymCreate = "zmpctl_plugin_create";
constexpr const char* kSymDestroy = "zmpctl_plugin_destroy";
constexpr std::array<std::string_view, 4> kKinds = {"backend", "estimator", "law", "interpolator"};
constexpr const char* kRebuild = "rebuild the plugin against this zmpctl";

[[noreturn]] void fail(const fs::path& file, const std::string& reason) {
  throw PluginError(file.string() + ": " + reason);
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string s;
  for (const auto& item : items) {
    if (!s.empty()) s += separator;
    s += item;
  }
  return s;
}

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

// "a", or "one of a | b | c" (ConfigIssue::format separates expected and found by a comma).
std::string one_of(const std::vector<std::string>& items) {
  return items.size() == 1 ? items.front() : "one of " + join(items, " | ");
}

// A loaded and handshaken plugin library.
struct Loaded {
  std::shared_ptr<Library> library;
  const zmpctl_plugin_descriptor* descriptor = nullptr;
  CreateFn* create = nullptr;
  DestroyFn* destroy = nullptr;
};

struct LibraryCache {
  std::mutex mutex;
  std::map<fs::path, std::weak_ptr<Library>> by_path;
};

LibraryCache& library_cache() {
  static auto* cache = new LibraryCache;  // leaked: see the file comment
  return *cache;
}

// dlopen the file (RTLD_LOCAL | RTLD_NOW, so an unresolved dependency fails here and not at
// the first call) or reuse the handle that is already open for it.
std::shared_ptr<Library> open_library(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "file does not exist");
  if (fs::is_directory(file, ec)) fail(file, "is a directory, not a shared library");
  fs::path key = fs::weakly_canonical(file, ec);
  if (ec) key = fs::absolute(file).lexically_normal();

  LibraryCache& cache = library_cache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  for (auto it = cache.by_path.begin(); it != cache.by_path.end();) {
    it = it->second.expired() ? cache.by_path.erase(it) : std::next(it);
  }
  if (auto found = cache.by_path.find(key); found != cache.by_path.end()) {
    if (auto library = found->second.lock()) return library;
  }

  auto library = std::make_shared<Library>();
  boost::dll::fs::error_code load_ec;
  ::dlerror();  // clear a stale message
  // ZMPCTL_KEEP_PLUGINS_MAPPED=1 (set for the sanitizer test runs) keeps each library mapped after its
  // last object is gone (RTLD_NODELETE): LeakSanitizer scans only the globals of mapped libraries, so an
  // engine's process-wide allocations (ODE's, released only by dCloseODE) would be reported as leaks
  // once the plugin is unmapped. Without it, libraries unload as soon as nothing of theirs is alive.
  auto mode = boost::dll::load_mode::rtld_local | boost::dll::load_mode::rtld_now;
  if (const char* keep = std::getenv("ZMPCTL_KEEP_PLUGINS_MAPPED"); keep && std::strcmp(keep, "1") == 0)
    mode = mode | static_cast<boost::dll::load_mode::type>(RTLD_NODELETE);
  library->load(key, mode, load_ec);
  if (load_ec || !library->is_loaded()) {
    // Boost.DLL reports only an errno-style code; the useful text is dlerror()'s, which
    // nothing has reset since the failed dlopen.
    const char* text = ::dlerror();
    std::string reason = text ? text : load_ec.message();
    // dlerror() usually repeats the path; say it once.
    for (const std::string& prefix : {key.string() + ": ", file.string() + ": "}) {
      if (reason.rfind(prefix, 0) == 0) {
        reason.erase(0, prefix.size());
        break;
      }
    }
    fail(file, "not a loadable shared library: " + reason);
  }
  cache.by_path[key] = library;
  return library;
}

std::string sdk_text(std::uint32_t major, std::uint32_t minor, const char* hash) {
  return "SDK " + std::to_string(major) + "." + std::to_string(minor) + " (interface " +
         (hash ? std::string(hash) : std::string("null")) + ")";
}

// Everything in the plugin's ABI info that differs from the host's, each naming both sides;
// empty when they match.
std::vector<std::string> abi_mismatches(const zmpctl_plugin_abi_info& plugin) {
  const zmpctl_plugin_abi_info host = plugin_abi_info();
  std::vector<std::string> out;
  if (plugin.info_size != host.info_size) {
    out.push_back("ABI info size " + std::to_string(plugin.info_size) + " bytes, host " +
                  std::to_string(host.info_size));
    return out;  // the rest of the struct cannot be read safely
  }
  const bool same_hash = plugin.interface_hash && std::strcmp(plugin.interface_hash, host.interface_hash) == 0;
  if (plugin.sdk_major != host.sdk_major || plugin.sdk_minor > host.sdk_minor || !same_hash) {
    out.push_back("plugin built against zmpctl " + sdk_text(plugin.sdk_major, plugin.sdk_minor, plugin.interface_hash) +
                  ", host is zmpctl " + sdk_text(host.sdk_major, host.sdk_minor, host.interface_hash));
  }
  if (!plugin.abi_tag || std::strcmp(plugin.abi_tag, host.abi_tag) != 0) {
    out.push_back(std::string("plugin compiled for C++ ABI \"") + (plugin.abi_tag ? plugin.abi_tag : "null") +
                  "\", host for \"" + host.abi_tag + "\"");
  }
  if (plugin.type_count != host.type_count || !plugin.types) {
    out.push_back("plugin lists " + std::to_string(plugin.type_count) + " crossing types, host " +
                  std::to_string(host.type_count));
    return out;
  }
  for (std::uint32_t i = 0; i < host.type_count; ++i) {
    const auto& p = plugin.types[i];
    const auto& h = host.types[i];
    const std::string name = h.name;
    if (!p.name || name != p.name) {
      out.push_back("crossing type " + std::to_string(i) + " is " + (p.name ? std::string(p.name) : "null") +
                    " in the plugin, " + name + " in the host");
    } else if (p.size != h.size || p.align != h.align) {
      out.push_back(name + ": plugin " + std::to_string(p.size) + " bytes (align " + std::to_string(p.align) +
                    "), host " + std::to_string(h.size) + " bytes (align " + std::to_string(h.align) + ")");
    }
  }
  return out;
}

// The handshake, in the only safe order: the ABI version function (the layout of the ABI info
// and the descriptor), then the ABI info (SDK version, interface hash, C++ ABI tag, crossing
// type sizes), then the other symbols, and only when all match is the descriptor read
// (descriptor_size double-checks its layout).
Loaded load_plugin(const fs::path& file) {
  Loaded loaded;
  loaded.library = open_library(file);
  const Library& lib = *loaded.library;

  std::vector<std::string> missing;
  for (const char* symbol : {kSymAbiVersion, kSymAbiInfo, kSymDescribe, kSymCreate, kSymDestroy}) {
    if (!lib.has(symbol)) missing.emplace_back(symbol);
  }
  auto fail_missing = [&] {
    fail(file, std::string(missing.size() == 1 ? "missing symbol " : "missing symbols ") + join(missing, ", ") +
                   "; not a zmpctl plugin");
  };
  if (!lib.has(kSymAbiVersion)) fail_missing();
  // The version first: a plugin of another ABI may well have other symbols.
  const std::uint32_t abi = lib.get<AbiVersionFn>(kSymAbiVersion)();
  if (abi != kPluginAbiVersion) {
    fail(file, "plugin ABI version " + std::to_string(abi) + ", host expects " + std::to_string(kPluginAbiVersion) +
                   "; " + kRebuild);
  }
  if (!lib.has(kSymAbiInfo)) {
    fail(file,
         std::string("missing symbol ") + kSymAbiInfo + ": built against a zmpctl SDK older than 1.0; " + kRebuild);
  }
  const zmpctl_plugin_abi_info* abi_info = lib.get<AbiInfoFn>(kSymAbiInfo)();
  if (!abi_info) fail(file, std::string(kSymAbiInfo) + "() returned null");
  if (const auto mismatches = abi_mismatches(*abi_info); !mismatches.empty()) {
    fail(file, "incompatible with this host: " + join(mismatches, "; ") + "; " + kRebuild);
  }
  if (!missing.empty()) fail_missing();
  const zmpctl_plugin_descriptor* d = lib.get<DescribeFn>(kSymDescribe)();
  if (!d) fail(file, std::string(kSymDescribe) + "() returned null");
  if (d->abi_version != kPluginAbiVersion) {
    fail(file, "descriptor abi_version " + std::to_string(d->abi_version) + ", host expects " +
                   std::to_string(kPluginAbiVersion) + "; " + kRebuild);
  }
  if (d->descriptor_size != sizeof(zmpctl_plugin_descriptor)) {
    fail(file, "descriptor size " + std::to_string(d->descriptor_size) + " bytes, host expects " +
                   std::to_string(sizeof(zmpctl_plugin_descriptor)) + "; " + kRebuild);
  }
  loaded.descriptor = d;
  loaded.create = &lib.get<CreateFn>(kSymCreate);
  loaded.destroy = &lib.get<DestroyFn>(kSymDestroy);
  return loaded;
}

std::string descriptor_string(const fs::path& file, const char* value, const char* field, bool required_non_empty) {
  if (!value) fail(file, std::string("descriptor field ") + field + " is null");
  std::string s(value);
  if (required_non_empty && s.empty()) fail(file, std::string("descriptor field ") + field + " is empty");
  return s;
}

// Parse a schema with valijson; throws whatever valijson throws for a schema it rejects.
void compile_schema(const json& schema_json, valijson::Schema& schema) {
  valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
  valijson::adapters::NlohmannJsonAdapter adapter(schema_json);
  parser.populateSchema(adapter, schema);
}

PluginInfo read_descriptor(const fs::path& file, const zmpctl_plugin_descriptor& d) {
  PluginInfo info;
  info.path = file;
  info.name = descriptor_string(file, d.name, "name", true);
  info.kind = descriptor_string(file, d.kind, "kind", true);
  info.version = descriptor_string(file, d.version, "version", false);
  info.summary = descriptor_string(file, d.summary, "summary", false);
  const std::string schema_text = descriptor_string(file, d.params_schema, "params_schema", true);
  const std::string caps_text = descriptor_string(file, d.capabilities, "capabilities", true);

  if (std::find(kKinds.begin(), kKinds.end(), info.kind) == kKinds.end()) {
    fail(file, "plugin " + in_quotes(info.name) + " has unknown kind " + in_quotes(info.kind) +
                   "; expected backend, estimator, law or interpolator");
  }

  try {
    info.params_schema = json::parse(schema_text);
  } catch (const json::exception& e) {
    fail(file, "params_schema is not valid JSON: " + std::string(e.what()));
  }
  if (!info.params_schema.is_object()) {
    fail(file, "params_schema must be a JSON object, found " + std::string(info.params_schema.type_name()));
  }
  try {
    valijson::Schema schema;
    compile_schema(info.params_schema, schema);
  } catch (const std::exception& e) {
    fail(file, "params_schema is not a valid JSON Schema: " + std::string(e.what()));
  }

  json caps;
  try {
    caps = json::parse(caps_text);
  } catch (const json::exception& e) {
    fail(file, "capabilities is not valid JSON: " + std::string(e.what()));
  }
  const bool all_strings =
      caps.is_array() && std::all_of(caps.begin(), caps.end(), [](const json& c) { return c.is_string(); });
  if (!all_strings) fail(file, "capabilities must be a JSON array of strings, found " + caps.dump());
  for (const auto& c : caps) info.capabilities.push_back(c.get<std::string>());
  return info;
}

bool is_plugin_file_name(const std::string& name) {
  constexpr std::string_view prefix = "zmpctl_";
  constexpr std::string_view suffix = ".so";
  return name.size() > prefix.size() + suffix.size() && name.rfind(prefix, 0) == 0 &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ---- parameter validation ---------------------------------------------------------------

bool is_index(const std::string& step) {
  return !step.empty() && step.size() < 10 &&
         std::all_of(step.begin(), step.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
}

std::string escape_pointer_token(const std::string& token) {
  std::string s;
  for (char c : token) {
    if (c == '~') s += "~0";
    else if (c == '/') s += "~1";
    else s += c;
  }
  return s;
}

// Follow a local "$ref" ("#/definitions/x"); other refs are left alone (valijson rejects
// remote ones when the schema is compiled).
const json* resolve_ref(const json& root, const json* node) {
  for (int depth = 0; node && depth < 16; ++depth) {
    if (!node->is_object() || !node->contains("$ref") || !(*node)["$ref"].is_string()) break;
    const std::string ref = (*node)["$ref"].get<std::string>();
    if (ref.empty() || ref[0] != '#') return nullptr;
    try {
      node = &root.at(json::json_pointer(ref.substr(1)));
    } catch (const json::exception&) {
      return nullptr;
    }
  }
  return node;
}

bool matches_pattern_property(const json* schema, const std::string& key) {
  if (!schema || !schema->contains("patternProperties")) return false;
  const json& patterns = (*schema)["patternProperties"];
  if (!patterns.is_object()) return false;
  for (const auto& [pattern, sub] : patterns.items()) {
    try {
      if (std::regex_search(key, std::regex(pattern, std::regex::ECMAScript))) return true;
    } catch (const std::regex_error&) {
    }
  }
  return false;
}

// The sub-schema that applies to @p step of @p parent (nullptr when it cannot be told).
const json* child_schema(const json& root, const json* schema, const json& parent, const std::string& step) {
  schema = resolve_ref(root, schema);
  if (!schema || !schema->is_object()) return nullptr;
  if (parent.is_object()) {
    if (schema->contains("properties") && (*schema)["properties"].contains(step)) {
      return resolve_ref(root, &(*schema)["properties"][step]);
    }
    if (schema->contains("additionalProperties") && (*schema)["additionalProperties"].is_object()) {
      return resolve_ref(root, &(*schema)["additionalProperties"]);
    }
    return nullptr;
  }
  if (parent.is_array() && is_index(step) && schema->contains("items")) {
    const json& items = (*schema)["items"];
    if (items.is_object()) return resolve_ref(root, &items);
    if (items.is_array()) {
      const std::size_t index = std::stoul(step);
      if (index < items.size()) return resolve_ref(root, &items[index]);
      if (schema->contains("additionalItems") && (*schema)["additionalItems"].is_object()) {
        return resolve_ref(root, &(*schema)["additionalItems"]);
      }
    }
  }
  return nullptr;
}

// Where a valijson error points: the value, its schema, and the JSON pointer to it.
struct Located {
  std::string pointer;  // relative to params, "" for params itself
  const json* value = nullptr;
  const json* schema = nullptr;
};

// valijson's context is {"<root>", "[kp]", "[0]", ...}; brackets hold an object key or an
// array index, which only the document can tell apart.
Located locate(const json& params, const json& root_schema, const std::vector<std::string>& context) {
  Located at{"", &params, resolve_ref(root_schema, &root_schema)};
  for (std::size_t i = 1; i < context.size(); ++i) {
    std::string step = context[i];
    if (step.size() >= 2 && step.front() == '[' && step.back() == ']') {
      step = step.substr(1, step.size() - 2);
    }
    at.pointer += "/" + escape_pointer_token(step);
    const json* parent = at.value;
    if (!parent) continue;
    at.schema = child_schema(root_schema, at.schema, *parent, step);
    at.value = nullptr;
    if (parent->is_object() && parent->contains(step)) {
      at.value = &(*parent)[step];
    } else if (parent->is_array() && is_index(step)) {
      const std::size_t index = std::stoul(step);
      if (index < parent->size()) at.value = &(*parent)[index];
    }
  }
  return at;
}

std::string show_value(const json* value) {
  if (!value) return "";
  if (value->is_object()) return "an object";
  if (value->is_array()) return "an array of " + std::to_string(value->size());
  std::string s = value->dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string show_type(const json* value) {
  if (!value) return "";
  std::string s = value->type_name();
  if (value->is_number_integer()) s = "integer";
  if (value->is_primitive() && !value->is_null()) s += " " + show_value(value);
  return s;
}

std::string schema_types(const json* schema) {
  if (!schema || !schema->contains("type")) return "";
  const json& type = (*schema)["type"];
  if (type.is_string()) return type.get<std::string>();
  std::vector<std::string> names;
  for (const auto& t : type) {
    if (t.is_string()) names.push_back(t.get<std::string>());
  }
  return join(names, " or ");
}

std::string schema_number(const json* schema, const char* key, const std::string& fallback) {
  if (schema && schema->contains(key) && (*schema)[key].is_number()) return (*schema)[key].dump();
  return fallback;
}

// Lowercase first letter, no trailing period.
std::string tidy(std::string s) {
  while (!s.empty() && (s.back() == '.' || s.back() == ' ')) s.pop_back();
  if (!s.empty() && std::isupper(static_cast<unsigned char>(s[0])) &&
      !(s.size() > 1 && std::isupper(static_cast<unsigned char>(s[1])))) {
    s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  }
  return s;
}

bool starts_with(const std::string& s, std::string_view prefix) { return s.rfind(prefix, 0) == 0; }

// valijson repeats a failure of a property or an item at every enclosing level; the
// innermost error says it all.
bool is_summary(const std::string& description) {
  return starts_with(description, "Failed to validate against schema associated with property") ||
         starts_with(description, "Failed to validate against schema associated with pattern") ||
         starts_with(description, "Failed to validate item #") ||
         starts_with(description, "Failed to validate against additional properties schema");
}

std::vector<std::string> property_names(const json* schema) {
  std::vector<std::string> names;
  if (schema && schema->contains("properties") && (*schema)["properties"].is_object()) {
    for (const auto& [key, sub] : (*schema)["properties"].items()) names.push_back(key);
  }
  return names;
}

// One valijson error → one or more issues. The common cases are recognised by valijson
// 1.0's wording and rewritten with expected/found from the schema; anything else keeps
// valijson's text (tidied), so a different valijson degrades the wording, not the pointer.
void convert_error(const valijson::ValidationResults::Error& error, const json& params, const json& schema,
                   const std::string& file, const std::string& base, std::vector<ConfigIssue>& out) {
  const Located at = locate(params, schema, error.context);
  const std::string& d = error.description;
  ConfigIssue issue{file, base + at.pointer, tidy(d), "", "", ""};

  if (starts_with(d, "Object contains a property that could not be validated")) {
    // valijson names only the first unknown key; report each, with a suggestion.
    const std::vector<std::string> known = property_names(at.schema);
    if (at.value && at.value->is_object()) {
      for (const auto& [key, unused] : at.value->items()) {
        if (std::find(known.begin(), known.end(), key) != known.end()) continue;
        if (matches_pattern_property(at.schema, key)) continue;
        ConfigIssue unknown{file,
                            issue.pointer + "/" + escape_pointer_token(key),
                            "unknown key " + in_quotes(key),
                            known.empty() ? "no keys" : one_of(known),
                            key,
                            ""};
        const std::string guess = did_you_mean(key, known);
        if (!guess.empty()) unknown.hint = "did you mean " + in_quotes(guess) + "?";
        out.push_back(std::move(unknown));
      }
      return;
    }
  } else if (starts_with(d, "Value type not permitted by 'type' constraint")) {
    issue.message = "wrong type";
    issue.expected = schema_types(at.schema);
    issue.found = show_type(at.value);
  } else if (starts_with(d, "Expected number greater than or equal to ")) {
    issue.message = "out of range";
    issue.expected = ">= " + schema_number(at.schema, "minimum", d.substr(41));
    issue.found = show_value(at.value);
  } else if (starts_with(d, "Expected number greater than ")) {
    issue.message = "out of range";
    issue.expected = "> " + schema_number(at.schema, "exclusiveMinimum", d.substr(29));
    issue.found = show_value(at.value);
  } else if (starts_with(d, "Expected number less than or equal to ")) {
    issue.message = "out of range";
    issue.expected = "<= " + schema_number(at.schema, "maximum", d.substr(38));
    issue.found = show_value(at.value);
  } else if (starts_with(d, "Expected number less than ")) {
    issue.message = "out of range";
    issue.expected = "< " + schema_number(at.schema, "exclusiveMaximum", d.substr(26));
    issue.found = show_value(at.value);
  } else if (starts_with(d, "Failed to match against any enum values")) {
    issue.message = "not one of the allowed values";
    if (at.schema && at.schema->contains("enum") && (*at.schema)["enum"].is_array()) {
      std::vector<std::string> values;
      for (const auto& v : (*at.schema)["enum"]) values.push_back(v.dump());
      issue.expected = join(values, " | ");
    }
    issue.found = show_value(at.value);
  } else if (starts_with(d, "Missing required property '")) {
    const std::string key = d.substr(27, d.rfind('\'') - 27);
    issue.message = "missing required key " + in_quotes(key);
  } else if (at.value && at.value->is_primitive()) {
    issue.found = show_value(at.value);
  }
  out.push_back(std::move(issue));
}

}  // namespace

// ---- PluginRegistry ---------------------------------------------------------------------

std::vector<fs::path> PluginRegistry::default_search_path() {
  std::vector<fs::path> dirs;
  auto add = [&dirs](const fs::path& dir) {
    std::error_code ec;
    if (dir.empty()) return;
    const fs::path p = fs::absolute(dir, ec).lexically_normal();
    if (ec || !fs::is_directory(p, ec)) return;
    for (const auto& known : dirs) {
      if (fs::equivalent(known, p, ec)) return;
    }
    dirs.push_back(p);
  };

  if (const char* env = std::getenv("ZMPCTL_PLUGIN_PATH")) {
    const std::string value(env);
    std::size_t begin = 0;
    while (begin <= value.size()) {
      const std::size_t end = std::min(value.find(':', begin), value.size());
      add(value.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  boost::dll::fs::error_code ec;
  const fs::path exe = boost::dll::program_location(ec);  // /proc/self/exe
  if (!ec && !exe.empty()) {
    // The build tree's layout (bin/, lib/zmpctl/) and the install tree's (GNUInstallDirs).
    add(exe.parent_path() / ".." / "lib" / "zmpctl");
    if (fs::path(ZMPCTL_INSTALL_PLUGIN_RELDIR) != fs::path("lib/zmpctl"))
      add(exe.parent_path() / ".." / ZMPCTL_INSTALL_PLUGIN_RELDIR);
    add(exe.parent_path());
  }
  return dirs;
}

PluginRegistry::PluginRegistry(std::vector<fs::path> dirs) : dirs_(std::move(dirs)) {
  std::map<std::string, std::size_t> index_by_name;
  for (const auto& dir : dirs_) {
    std::error_code ec;
    if (!fs::exists(dir, ec)) {
      problems_.push_back(dir.string() + ": plugin directory does not exist");
      continue;
    }
    if (!fs::is_directory(dir, ec)) {
      problems_.push_back(dir.string() + ": not a directory");
      continue;
    }
    std::vector<fs::path> files;
    fs::directory_iterator it(dir, ec);
    for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
      std::error_code type_ec;
      if (is_plugin_file_name(it->path().filename().string()) && it->is_regular_file(type_ec)) {
        files.push_back(it->path());
      }
    }
    if (ec) problems_.push_back(dir.string() + ": cannot list directory: " + ec.message());
    std::sort(files.begin(), files.end());

    for (const auto& file : files) {
      try {
        PluginInfo info = inspect(file);
        if (auto first = index_by_name.find(info.name); first != index_by_name.end()) {
          problems_.push_back(file.string() + ": plugin " + in_quotes(info.name) + " shadowed by " +
                              plugins_[first->second].path.string());
          continue;
        }
        index_by_name.emplace(info.name, plugins_.size());
        plugins_.push_back(std::move(info));
      } catch (const PluginError& e) {
        problems_.emplace_back(e.what());
      } catch (const std::exception& e) {
        problems_.push_back(file.string() + ": " + e.what());
      }
    }
  }
}

PluginInfo PluginRegistry::inspect(const fs::path& file) {
  const Loaded loaded = load_plugin(file);
  return read_descriptor(file, *loaded.descriptor);
}

const PluginInfo& PluginRegistry::find(const std::string& kind, const std::string& name, const std::string& file,
                                       const std::string& pointer) const {
  std::vector<std::string> same_kind;
  const PluginInfo* other_kind = nullptr;
  for (const auto& p : plugins_) {
    if (p.name == name) {
      if (p.kind == kind) return p;
      other_kind = &p;
    }
    if (p.kind == kind) same_kind.push_back(p.name);
  }
  ConfigIssue issue;
  issue.file = file;
  issue.pointer = pointer;
  issue.expected = same_kind.empty() ? "an installed " + kind + " plugin (there are none)" : one_of(same_kind);
  issue.found = name;
  if (other_kind) {
    issue.message = "plugin " + in_quotes(name) + " is a " + other_kind->kind + ", not a " + kind;
    issue.found = name + " (" + other_kind->kind + ", " + other_kind->path.string() + ")";
  } else {
    issue.message = "unknown " + kind + " plugin " + in_quotes(name);
  }
  const std::string guess = did_you_mean(name, same_kind);
  issue.hint =
      guess.empty() ? "run `zmpctl plugins` to list what is installed" : "did you mean " + in_quotes(guess) + "?";
  throw ConfigError(std::move(issue));
}

json PluginRegistry::validate_params(const PluginInfo& info, const json& params, const std::string& file,
                                     const std::string& pointer) {
  return validate_params_at(info, params, file, pointer + "/params");
}

json PluginRegistry::validate_params_at(const PluginInfo& info, const json& params, const std::string& file,
                                        const std::string& base) {
  const json given = params.is_null() ? json::object() : params;
  if (!given.is_object()) {
    throw ConfigError(ConfigIssue{file, base, "params of " + in_quotes(info.name) + " must be an object", "object",
                                  show_type(&given), ""});
  }

  const json& schema_json = info.params_schema.is_null() ? json::object() : info.params_schema;
  valijson::Schema schema;
  try {
    compile_schema(schema_json, schema);
  } catch (const std::exception& e) {
    throw PluginError(info.name + " (" + info.path.string() +
                      "): params_schema is not a valid JSON Schema: " + e.what());
  }

  valijson::ValidationResults results;
  try {
    valijson::Validator validator(valijson::Validator::kStrongTypes);
    valijson::adapters::NlohmannJsonAdapter target(given);
    validator.validate(schema, target, &results);
  } catch (const std::exception& e) {
    throw PluginError(info.name + " (" + info.path.string() + "): cannot validate params: " + e.what());
  }

  std::vector<valijson::ValidationResults::Error> errors(results.begin(), results.end());
  std::vector<ConfigIssue> issues;
  for (const auto& error : errors) {
    if (is_summary(error.description)) {
      // Dropped when a more specific error lies at or below its context.
      const bool covered = std::any_of(errors.begin(), errors.end(), [&](const auto& other) {
        return &other != &error && !is_summary(other.description) && other.context.size() >= error.context.size() &&
               std::equal(error.context.begin(), error.context.end(), other.context.begin());
      });
      if (covered) continue;
    }
    convert_error(error, given, schema_json, file, base, issues);
  }
  if (!issues.empty()) {
    std::vector<ConfigIssue> unique;
    std::set<std::pair<std::string, std::string>> seen;
    for (auto& issue : issues) {
      if (seen.insert({issue.pointer, issue.message}).second) unique.push_back(std::move(issue));
    }
    throw ConfigError(std::move(unique));
  }

  json filled = given;
  fill_defaults(schema_json, filled);
  return filled;
}

void PluginRegistry::fill_defaults(const json& schema, json& params) {
  if (!params.is_object() || !schema.is_object()) return;
  const auto props = schema.find("properties");
  if (props == schema.end() || !props->is_object()) return;
  for (const auto& [key, sub] : props->items()) {
    if (!sub.is_object()) continue;
    if (!params.contains(key) && sub.contains("default")) params[key] = sub["default"];
    // An object given (or defaulted) gets the defaults of its own properties.
    if (params.contains(key) && params[key].is_object()) fill_defaults(sub, params[key]);
  }
}

void* PluginRegistry::create_raw(const PluginInfo& info, const json& params, const std::string& file,
                                 const std::string& pointer, PluginDeleter& deleter) {
  return create_raw_at(info, params, file, pointer + "/params", deleter);
}

void* PluginRegistry::create_raw_at(const PluginInfo& info, const json& params, const std::string& file,
                                    const std::string& params_pointer, PluginDeleter& deleter) {
  const json full = validate_params_at(info, params, file, params_pointer);
  const Loaded loaded = load_plugin(info.path);
  const zmpctl_plugin_descriptor& d = *loaded.descriptor;
  if (!d.name || info.name != d.name || !d.kind || info.kind != d.kind) {
    fail(info.path,
         "file changed since it was inspected: it no longer provides " + info.kind + " plugin " + in_quotes(info.name));
  }

  const std::string text = full.dump();
  std::array<char, 1024> error{};
  void* object = nullptr;
  try {
    object = loaded.create(text.c_str(), error.data(), error.size());
  } catch (const std::exception& e) {  // a plugin not written with ZMPCTL_PLUGIN
    std::snprintf(error.data(), error.size(), "%s", e.what());
  } catch (...) {
    std::snprintf(error.data(), error.size(), "unknown exception");
  }
  if (!object) {
    error.back() = '\0';
    const std::string message = error[0] ? error.data() : "no message given";
    throw PluginError(info.name + " (" + info.path.string() + "): constructor failed: " + message);
  }
  deleter.destroy = loaded.destroy;
  deleter.library = loaded.library;
  return object;
}

void check_created(const PluginInfo& info, const Backend& backend) {
  std::vector<std::string> described = backend.describe().capabilities;
  std::vector<std::string> declared = info.capabilities;
  std::sort(described.begin(), described.end());
  std::sort(declared.begin(), declared.end());
  if (described != declared)
    fail(info.path, "describe() reports capabilities [" + join(described, ", ") + "] but the descriptor declares [" +
                        join(declared, ", ") + "]; the plugin must read both from one list");
}

std::vector<std::string> string_list(const char* json_array) {
  std::vector<std::string> out;
  for (const auto& item : json::parse(json_array)) out.push_back(item.get<std::string>());
  return out;
}

}  // namespace zmpctl
