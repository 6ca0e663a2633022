#pragma once
/// @file Recorder: a preallocated table of per-tick rows (doubles), appended by the control
/// tick without allocation, formatting or I/O. With stream_to() a writer thread appends the
/// completed rows to a CSV file while the run goes on (the table is its queue: single
/// producer, single consumer, nothing copied), so that a run killed part way (SIGKILL, the OOM
/// killer, a crashing plugin) keeps its log up to a few milliseconds of wall time before the
/// kill. The file only ever holds whole lines: each batch is formatted in the writer's own
/// buffer and written with write(2) at a line boundary.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace zmpctl {

class McapLog;
class RobotModel;

class Recorder {
 public:
  /// Nothing is allocated for the rows until allocate().
  Recorder(std::vector<std::string> columns, std::size_t capacity_rows);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Allocate (and touch) the rows, and empty the table; before the first tick.
  void allocate();

  std::size_t columns() const noexcept { return names_.size(); }
  std::size_t rows() const noexcept { return rows_; }
  std::uint64_t dropped() const noexcept { return dropped_; }
  const std::vector<std::string>& names() const noexcept { return names_; }
  std::size_t column(const std::string& name) const;  ///< npos if absent

  /// Pointer to the next row (columns() doubles) or nullptr when full (counted as dropped).
  /// Handing out row i publishes rows [0, i) to the writer: they are complete.
  double* next_row() noexcept {
    published_.store(rows_, std::memory_order_release);
    if (rows_ >= capacity_) {
      ++dropped_;
      return nullptr;
    }
    return data_.data() + (rows_++) * names_.size();
  }
  const double* row(std::size_t i) const noexcept { return data_.data() + i * names_.size(); }

  /// The slot of the next row, to fill before deciding whether to keep it: commit_row() keeps
  /// it, the next pending_row() (or next_row()) call reuses it otherwise — so that a decimated
  /// log can still keep the last tick before a stop. Publishes rows [0, rows()) like next_row().
  /// nullptr when the table is full.
  double* pending_row() noexcept {
    published_.store(rows_, std::memory_order_release);
    return rows_ >= capacity_ ? nullptr : data_.data() + rows_ * names_.size();
  }
  /// Keep the row pending_row() handed out (it becomes rows() - 1); counted as dropped when
  /// the table was full.
  void commit_row() noexcept {
    if (rows_ >= capacity_) ++dropped_;
    else ++rows_;
  }

  /// Significant digits of the numbers written: 10 (the default, log.csv) or 17 (every double
  /// read back bit for bit, frames.csv). Before stream_to().
  void set_digits(int digits) noexcept { digits_ = digits < 17 ? 10 : 17; }

  /// Declare that column @p col holds indices into @p labels (written as text).
  void set_labels(std::size_t col, std::vector<std::string> labels);

  /// Start streaming to @p path: the header now, then every published row, written by a
  /// writer thread at least every @p flush_period_s of wall time. Throws std::runtime_error
  /// if the file cannot be created.
  void stream_to(const std::filesystem::path& path, double flush_period_s = 0.01);
  /// Publish every row, let the writer write them, stop it and close the file. Throws
  /// std::runtime_error naming the file if a write failed (disk full ...). No-op if not streaming.
  void close();
  /// Also write every streamed row to an MCAP file at @p path (docs/logs.md), from the same
  /// writer thread, in zstd chunks written whole at least every @p chunk_period_s of wall time
  /// (a killed run loses at most that much). Before stream_to(); the model must outlive the
  /// recorder. Throws std::runtime_error if the file cannot be created.
  void also_mcap(const std::filesystem::path& path, const RobotModel& model, double chunk_period_s = 0.1);
  /// After close(): end the MCAP file with its summary section, @p summary_json as its
  /// "summary" metadata. Without it (a killed run, a destroyed recorder) the file ends after its
  /// last chunk. No-op without also_mcap(). Throws std::runtime_error naming the file.
  void finish_mcap(const std::string& summary_json);
  /// Rows written to the stream so far.
  std::size_t rows_written() const noexcept { return written_.load(std::memory_order_acquire); }

  /// Write header and rows as CSV in one go. Throws std::runtime_error if the file cannot be written.
  void write_csv(const std::filesystem::path& path) const;

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

 private:
  void writer_loop();
  /// Append row @p r as one CSV line to @p out (at most line_bytes() characters); returns the end.
  char* format_row(std::size_t r, char* out) const noexcept;
  std::size_t line_bytes() const noexcept;

  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> labels_;
  std::vector<double> data_;
  std::size_t wanted_rows_ = 0;
  std::size_t capacity_ = 0;
  std::size_t rows_ = 0;
  std::uint64_t dropped_ = 0;
  int digits_ = 10;

  // Streaming.
  std::atomic<std::size_t> published_{0};
  std::atomic<std::size_t> written_{0};
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;  // under mutex_
  int fd_ = -1;
  std::string path_;
  double flush_period_s_ = 0.01;
  std::vector<char> buffer_;       // the writer's batch of whole lines
  std::string error_;              // first write error (writer thread; read after join)
  std::unique_ptr<McapLog> mcap_;  // also_mcap(): written by the writer thread
  double mcap_period_s_ = 0.1;
  std::size_t mcap_next_ = 0;  // next row to encode (writer thread)
};

}  // namespace zmpctl
