#pragma once
// Reading the files of a run or compare directory, with errors that name the file and the fix.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace zmpctl::view {

/// Parse @p file as JSON; throws ConfigError naming the file, with @p what (what it should be).
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what);

/// Field @p key of @p object as the page shows it from a file a user may have edited: the value if
/// it has @p fallback's JSON type (any number for a number), else @p fallback (also when @p object
/// is not an object or has no such key). Never throws.
nlohmann::json lenient_field(const nlohmann::json& object, const char* key, const nlohmann::json& fallback);

/// @p path as a page shows it (titles, the scenario of a comparison or sweep): never an absolute path
/// of the machine that wrote the page. Relative to the working directory (where `zmpctl view`,
/// compare or sweep was run) when that climbs out of it by at most kMaxShownUpLevels ".."; else
/// "…/" and its last two components (a file name alone is not enough to tell
/// configs/scenarios/balance.json from another balance.json). A relative path (as a user typed it)
/// is kept, by the same rule on its "..". "" stays "".
std::string shown_path(const std::string& path);
inline constexpr int kMaxShownUpLevels = 2;

/// A value for the page, rounded to @p digits significant digits (a run's signals carry 7, well below a
/// pixel; a difference curve 6); NaN and infinities as null.
nlohmann::json page_number(double v, int digits);

}  // namespace zmpctl::view
