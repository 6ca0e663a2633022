#pragma once
// Reading the files of a run or compare directory, with errors that name the file and the fix.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace zmpctl::view {

/// Parse @p file as JSON; throws ConfigError naming the file, with @p what (what it should be).
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what);

/// A value for the page, rounded to @p digits significant digits (a run's signals carry 7, well below a
/// pixel; a difference curve 6); NaN and infinities as null.
nlohmann::json page_number(double v, int digits);

}  // namespace zmpctl::view
