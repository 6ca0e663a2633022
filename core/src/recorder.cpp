#include "zmpctl/host/recorder.hpp"

#include "mcap_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace zmpctl {

namespace {
constexpr std::size_t kNumberBytes = 26;  // "%.17g" of a double, with the comma: at most 25
constexpr std::size_t kBatchBytes = 1u << 20;

// Write all of [p, p + n) or set @p error.
bool write_all(int fd, const char* p, std::size_t n, const std::string& path, std::string& error) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      error = "error writing " + path + ": " + std::strerror(errno);
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}
}  // namespace

Recorder::Recorder(std::vector<std::string> columns, std::size_t capacity_rows)
    : names_(std::move(columns)), labels_(names_.size()), wanted_rows_(capacity_rows) {}

Recorder::~Recorder() {
  try {
    close();
  } catch (...) {
  }
  if (mcap_) mcap_->abandon();
}

void Recorder::also_mcap(const std::filesystem::path& path, const RobotModel& model, double chunk_period_s) {
  mcap_ = std::make_unique<McapLog>(model, names_, labels_);
  mcap_->open(path.string());
  mcap_period_s_ = chunk_period_s;
}

void Recorder::finish_mcap(const std::string& summary_json) {
  if (!mcap_ || !mcap_->is_open()) return;
  mcap_->finish(summary_json);
}

void Recorder::allocate() {
  // Touch every page now, not during the run. Not in the constructor: `validate` builds a
  // Runner without running it, and must not allocate in proportion to run.duration_s.
  if (capacity_ != wanted_rows_) {
    data_.assign(wanted_rows_ * names_.size(), 0.0);
    capacity_ = wanted_rows_;
  }
  rows_ = 0;
  dropped_ = 0;
  published_.store(0);
  written_.store(0);
}

std::size_t Recorder::column(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  return npos;
}

void Recorder::set_labels(std::size_t col, std::vector<std::string> labels) { labels_.at(col) = std::move(labels); }

std::size_t Recorder::line_bytes() const noexcept {
  std::size_t n = 1;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    std::size_t widest = kNumberBytes;
    for (const auto& l : labels_[c]) widest = std::max(widest, l.size() + 2);
    n += widest;
  }
  return n;
}

char* Recorder::format_row(std::size_t r, char* out) const noexcept {
  const double* row_data = row(r);
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (c) *out++ = ',';
    const double v = row_data[c];
    if (!labels_[c].empty()) {
      if (v >= 0.0 && v < static_cast<double>(labels_[c].size())) {
        const std::string& l = labels_[c][static_cast<std::size_t>(v)];
        std::memcpy(out, l.data(), l.size());
        out += l.size();
      } else {
        *out++ = '?';
      }
    } else if (std::isnan(v)) {
      std::memcpy(out, "nan", 3);
      out += 3;
    } else {
      out += std::snprintf(out, kNumberBytes, digits_ == 17 ? "%.17g" : "%.10g", v);
    }
  }
  *out++ = '\n';
  return out;
}

void Recorder::stream_to(const std::filesystem::path& path, double flush_period_s) {
  close();
  path_ = path.string();
  flush_period_s_ = flush_period_s;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  std::string header;
  for (std::size_t c = 0; c < names_.size(); ++c) header += (c ? "," : "") + names_[c];
  header += '\n';
  error_.clear();
  if (!write_all(fd_, header.data(), header.size(), path_, error_)) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(error_);
  }
  buffer_.assign(std::max(kBatchBytes, 2 * line_bytes()), '\0');
  written_.store(0);
  mcap_next_ = 0;
  stop_ = false;
  writer_ = std::thread([this] { writer_loop(); });
}

void Recorder::writer_loop() {
  const auto period = std::chrono::duration<double>(flush_period_s_);
  const std::size_t line = line_bytes();
  bool stopping = false;
  auto last_chunk = std::chrono::steady_clock::now();
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, period, [&] { return stop_; });
      stopping = stop_;
    }
    // Every row published so far, in batches of whole lines, each batch one write(2).
    const std::size_t published = published_.load(std::memory_order_acquire);
    std::size_t next = written_.load(std::memory_order_relaxed);
    while (next < published && error_.empty()) {
      char* p = buffer_.data();
      char* const end = buffer_.data() + buffer_.size();
      while (next < published && static_cast<std::size_t>(end - p) >= line) p = format_row(next++, p);
      if (!write_all(fd_, buffer_.data(), static_cast<std::size_t>(p - buffer_.data()), path_, error_)) break;
      written_.store(next, std::memory_order_release);
    }
    if (mcap_ && error_.empty()) {
      // The same rows as MCAP messages; a chunk goes to the file whole once it is full
      // (McapWriter) or chunk_period_s of wall time has passed: the crash-safety bound.
      const std::size_t done = written_.load(std::memory_order_relaxed);
      for (; mcap_next_ < done; ++mcap_next_) mcap_->write_row(row(mcap_next_));
      const auto now = std::chrono::steady_clock::now();
      if (stopping || now - last_chunk >= std::chrono::duration<double>(mcap_period_s_)) {
        if (!mcap_->flush()) error_ = mcap_->error();
        last_chunk = now;
      }
    }
    if (stopping) return;
  }
}

void Recorder::close() {
  if (!writer_.joinable()) return;
  published_.store(rows_, std::memory_order_release);  // the last row is complete too
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  writer_.join();
  if (::fsync(fd_) != 0 && error_.empty() && errno != EINVAL)
    error_ = "error writing " + path_ + ": " + std::strerror(errno);
  if (::close(fd_) != 0 && error_.empty()) error_ = "error writing " + path_ + ": " + std::strerror(errno);
  fd_ = -1;
  if (!error_.empty()) throw std::runtime_error(error_);
}

void Recorder::write_csv(const std::filesystem::path& path) const {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  for (std::size_t c = 0; c < names_.size(); ++c) std::fprintf(f.get(), "%s%s", c ? "," : "", names_[c].c_str());
  std::fputc('\n', f.get());
  std::vector<char> line(line_bytes());
  for (std::size_t r = 0; r < rows_; ++r) {
    const char* end = format_row(r, line.data());
    std::fwrite(line.data(), 1, static_cast<std::size_t>(end - line.data()), f.get());
  }
  if (std::fflush(f.get()) != 0) throw std::runtime_error("error writing " + path.string());
}

}  // namespace zmpctl
