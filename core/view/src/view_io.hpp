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

/// A value for the page, rounded to @p digits significant digits (a run's signals carry 7, well below a
/// pixel; a difference curve 6); NaN and infinities as null.
nlohmann::json page_number(double v, int digits);

}  // namespace zmpctl::view
