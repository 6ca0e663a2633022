#include "zmpctl/host/recorder.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace zmpctl {

Recorder::Recorder(std::vector<std::string> columns, std::size_t capacity_rows)
    : names_(std::move(columns)), labels_(names_.size()), capacity_(capacity_rows) {
  data_.assign(capacity_ * names_.size(), 0.0);  // touch every page now, not during the run
}

std::size_t Recorder::column(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  return npos;
}

void Recorder::set_labels(std::size_t col, std::vector<std::string> labels) { labels_.at(col) = std::move(labels); }

void Recorder::write_csv(const std::filesystem::path& path) const {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  for (std::size_t c = 0; c < names_.size(); ++c) std::fprintf(f.get(), "%s%s", c ? "," : "", names_[c].c_str());
  std::fputc('\n', f.get());
  for (std::size_t r = 0; r < rows_; ++r) {
    const double* row_data = row(r);
    for (std::size_t c = 0; c < names_.size(); ++c) {
      if (c) std::fputc(',', f.get());
      const double v = row_data[c];
      if (!labels_[c].empty()) {
        const auto k = static_cast<std::size_t>(v);
        std::fputs(k < labels_[c].size() ? labels_[c][k].c_str() : "?", f.get());
      } else if (std::isnan(v)) {
        std::fputs("nan", f.get());
      } else {
        std::fprintf(f.get(), "%.10g", v);
      }
    }
    std::fputc('\n', f.get());
  }
  if (std::fflush(f.get()) != 0) throw std::runtime_error("error writing " + path.string());
}

}  // namespace zmpctl
