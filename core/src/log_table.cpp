#include "zmpctl/host/log_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace zmpctl {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  for (auto& s : cells) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? "" : s.substr(b, e - b + 1);
  }
  return cells;
}

/// The cell as a number; false if it is not one (labels). "nan" is a number (NaN).
bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

LogTable LogTable::read_csv(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path.string() + ": is a directory, not a CSV file");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_csv(ss.str(), path.string());
}

LogTable LogTable::parse_csv(const std::string& text, const std::string& source) {
  LogTable t;
  t.source_ = source;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.find_first_not_of(" \t\r") == std::string::npos)
    throw std::runtime_error(source + ": empty file; expected a header row of column names (t, ...)");
  t.names_ = split_csv_line(line);
  for (std::size_t i = 0; i < t.names_.size(); ++i) {
    if (t.names_[i].empty())
      throw std::runtime_error(source + ": line 1: column " + std::to_string(i + 1) + " has no name");
    for (std::size_t j = 0; j < i; ++j)
      if (t.names_[j] == t.names_[i])
        throw std::runtime_error(source + ": line 1: duplicate column \"" + t.names_[i] + "\"");
  }
  const std::size_t n = t.names_.size();
  t.values_.assign(n, {});
  std::vector<std::vector<std::string>> raw(n);
  std::vector<bool> labels(n, false);
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split_csv_line(line);
    if (cells.size() != n)
      throw std::runtime_error(source + ": line " + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                               " cells, expected " + std::to_string(n) + " (one per header column)");
    for (std::size_t c = 0; c < n; ++c) {
      double v = NAN;
      if (!parse_number(cells[c], v)) {
        v = NAN;
        labels[c] = true;
      }
      t.values_[c].push_back(v);
      raw[c].push_back(cells[c]);
    }
    ++t.rows_;
  }
  t.text_.assign(n, {});
  for (std::size_t c = 0; c < n; ++c)
    if (labels[c]) t.text_[c] = std::move(raw[c]);
  return t;
}

std::size_t LogTable::column(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  return npos;
}

const std::vector<double>& LogTable::values(const std::string& name) const {
  const std::size_t c = column(name);
  if (c == npos) throw std::runtime_error(source_ + ": no column \"" + name + "\"");
  return values_[c];
}

const std::vector<std::string>& LogTable::text(const std::string& name) const {
  const std::size_t c = column(name);
  if (c == npos) throw std::runtime_error(source_ + ": no column \"" + name + "\"");
  return text_[c];
}

}  // namespace zmpctl
