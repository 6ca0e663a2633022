#pragma once
/// @file LogTable: a CSV time series read back into memory — a zmpctl `log.csv` (t, phase,
/// support, cop, …) or an external reference (e.g. model/ds_timeseries_*.csv). Columns are
/// kept by name; every cell is parsed as a number (NaN where it is "nan" or not a number),
/// and the raw text is kept for columns holding labels (phase, support).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace zmpctl {

class LogTable {
 public:
  /// Read @p path. Throws std::runtime_error naming the file (and line) when it cannot be
  /// opened, has no header, has a duplicate column, or a row with the wrong number of cells.
  static LogTable read_csv(const std::filesystem::path& path);
  /// Parse CSV text (used by read_csv and by tests); @p source names it in messages.
  static LogTable parse_csv(const std::string& text, const std::string& source);

  const std::string& source() const noexcept { return source_; }
  const std::vector<std::string>& names() const noexcept { return names_; }
  std::size_t rows() const noexcept { return rows_; }
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t column(const std::string& name) const noexcept;
  bool has(const std::string& name) const noexcept { return column(name) != npos; }
  /// Numeric values of a column (NaN for cells that are not numbers). Throws if absent.
  const std::vector<double>& values(const std::string& name) const;
  /// Raw cells of a column that holds any non-numeric text (labels); empty otherwise.
  const std::vector<std::string>& text(const std::string& name) const;

 private:
  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> values_;
  std::vector<std::vector<std::string>> text_;
  std::size_t rows_ = 0;
};

}  // namespace zmpctl
