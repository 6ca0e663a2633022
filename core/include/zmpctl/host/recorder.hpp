#pragma once
/// @file Recorder: a preallocated table of per-tick rows (doubles), appended without
/// allocation or formatting, and written as CSV after the run (or when it stops early),
/// so that the log is complete up to the last tick.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace zmpctl {

class Recorder {
 public:
  /// @p text_columns: indices of columns whose value is an index into @p labels[k]
  /// (e.g. phase names, support names), written as text.
  Recorder(std::vector<std::string> columns, std::size_t capacity_rows);

  std::size_t columns() const noexcept { return names_.size(); }
  std::size_t rows() const noexcept { return rows_; }
  std::uint64_t dropped() const noexcept { return dropped_; }
  const std::vector<std::string>& names() const noexcept { return names_; }
  std::size_t column(const std::string& name) const;  ///< npos if absent

  /// Pointer to the next row (columns() doubles) or nullptr when full (counted as dropped).
  double* next_row() noexcept {
    if (rows_ >= capacity_) {
      ++dropped_;
      return nullptr;
    }
    return data_.data() + (rows_++) * names_.size();
  }
  const double* row(std::size_t i) const noexcept { return data_.data() + i * names_.size(); }

  /// Declare that column @p col holds indices into @p labels (written as text).
  void set_labels(std::size_t col, std::vector<std::string> labels);
  /// Write header and rows as CSV. Throws std::runtime_error if the file cannot be written.
  void write_csv(const std::filesystem::path& path) const;

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> labels_;
  std::vector<double> data_;
  std::size_t capacity_ = 0;
  std::size_t rows_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace zmpctl
