#pragma once
// Strict reading of JSON text from users (scenario and robot files, --set values): the file
// must be a regular file of bounded size; nesting is limited (deep nesting would overflow the
// stack in the recursive copies later); a key given twice in one object is refused, naming
// both places (plain JSON keeps the last one silently); a number beyond the range of a double
// is refused with its place. Every failure is a ConfigError naming the source, the JSON
// pointer and the line, never a raw library message. Internal to the core.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace zmpctl::detail {

/// Deepest nesting of arrays and objects accepted (the shipped configs need about 10).
constexpr std::size_t kMaxJsonDepth = 64;
/// Largest config file read (the shipped ones are a few kB).
constexpr std::uintmax_t kMaxConfigFileBytes = 16u << 20;

/// The whole text of @p path. Throws ConfigError naming the file when it does not exist, is a
/// directory or not a regular file, cannot be read, or is larger than kMaxConfigFileBytes;
/// @p hint is added to the "cannot open" message (e.g. how relative paths are resolved).
std::string read_config_file(const std::string& path, const std::string& hint = "check the path");

/// Parse @p text strictly (see the file comment). @p source names the text in messages (a file
/// name, or "--set KEY=VALUE"); @p pointer_prefix is put before every JSON pointer reported
/// (e.g. "/environment/slope_rad" for an override's value). Throws ConfigError.
nlohmann::json parse_strict(std::string_view text, const std::string& source, const std::string& pointer_prefix = "");

/// 1-based line and column of byte @p offset in @p text, as "line L, column C".
std::string line_column(std::string_view text, std::size_t offset);

}  // namespace zmpctl::detail
