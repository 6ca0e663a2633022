#pragma once
/// @file McapWriter: an MCAP file (https://mcap.dev/spec, major version 0) written record by
/// record: magic, Header, the Schemas and Channels, then Messages gathered in zstd-compressed
/// Chunks, each followed by its Message Index records; at the end Data End, the summary section
/// (Schemas, Channels, Statistics, Chunk Indexes, Metadata Indexes) and the Footer.
///
/// Crash-safe by construction: every chunk and its message indexes go to the file in one
/// write(2), so a killed run's file is a valid prefix that a stream reader reads up to its last
/// chunk (@mcap/core's McapStreamReader reads records in order and needs no footer).
///
/// Allocation-free after open(): the chunk, its compressed copy, the message index entries and
/// the chunk index table are sized there (the chunk index table grows only past
/// kReservedChunks chunks), so that the recorder's writer thread allocates nothing in a run.
#include <zstd.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace zmpctl::mcap {

/// One message being built in place: write its payload into [data, data + capacity) and
/// call McapWriter::commit(size).
struct MessageSlot {
  char* data = nullptr;
  std::size_t capacity = 0;
};

class McapWriter {
 public:
  /// @p chunk_bytes: a chunk is closed once its records exceed this; @p max_message_bytes:
  /// the largest payload a message may have (begin_message() guarantees that much room).
  McapWriter(std::size_t chunk_bytes = 256 * 1024, std::size_t max_message_bytes = 64 * 1024);
  /// The same two limits, before open().
  void set_limits(std::size_t chunk_bytes, std::size_t max_message_bytes) noexcept {
    chunk_limit_ = chunk_bytes;
    max_message_ = max_message_bytes;
  }
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Create @p path, write magic and Header (profile "", library "zmpctl"). Throws
  /// std::runtime_error naming the file if it cannot be created.
  void open(const std::string& path);
  bool is_open() const noexcept { return fd_ >= 0; }

  /// Schema (encoding "jsonschema") and Channel (message encoding "json") records, written at
  /// once outside any chunk, before the first message. Ids start at 1 (0 means "no schema").
  std::uint16_t add_schema(const std::string& name, const std::string& json_schema);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic);

  /// Room for the payload of a message on @p channel at @p log_time_ns (closes the current
  /// chunk first when it could not hold max_message_bytes more).
  MessageSlot begin_message(std::uint16_t channel, std::uint64_t log_time_ns);
  /// The payload written is @p size bytes (≤ the slot's capacity).
  void commit(std::size_t size) noexcept;

  /// Compress the open chunk (if it holds a message) and write it and its message indexes.
  /// Returns false on a write error (error() says which).
  bool flush_chunk();
  /// Bytes in the open chunk (0 when none is open).
  std::size_t chunk_bytes_pending() const noexcept { return chunk_.size(); }

  /// Flush, then Data End, the summary section with a Metadata record named @p metadata_name
  /// holding @p metadata (key, value) written before Data End when @p metadata is non-empty,
  /// the Footer and the closing magic; close the file. Throws std::runtime_error on an error.
  void finish(const std::string& metadata_name, const std::vector<std::pair<std::string, std::string>>& metadata);
  /// Close without a summary (the file then ends after its last chunk, like a killed run's).
  void abandon() noexcept;

  const std::string& error() const noexcept { return error_; }
  std::uint64_t messages() const noexcept { return message_count_; }
  std::size_t chunks() const noexcept { return chunk_index_.size(); }

  static constexpr std::size_t kReservedChunks = 4096;
  static constexpr std::size_t kMaxChannels = 16;

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, message_index_length, compressed, uncompressed;
    std::array<std::uint64_t, kMaxChannels> index_offset{};  // channel id - 1 → its Message Index's offset (0: none)
  };
  struct Entry {
    std::uint16_t channel;
    std::uint64_t log_time_ns, offset;  // offset of the message record inside the chunk's records
  };
  bool write_out(const char* p, std::size_t n);  // to the file, counted in offset_ and the data CRC

  int fd_ = -1;
  std::string path_, error_;
  std::size_t chunk_limit_, max_message_;
  std::uint64_t offset_ = 0;  // bytes written so far
  std::uint32_t data_crc_state_ = 0;
  std::vector<std::string> schemas_, channels_;  // their records, repeated in the summary
  std::vector<std::uint16_t> channel_schema_;
  std::vector<std::uint64_t> channel_counts_;
  std::vector<std::uint32_t> channel_sequence_;

  std::string chunk_;       // the open chunk's records (capacity reserved)
  std::string compressed_;  // its zstd frame
  std::string out_;         // the chunk record and its message indexes, one write
  std::vector<Entry> entries_;
  std::size_t pending_start_ = 0;  // the message being built: its record's start in chunk_
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::uint64_t message_start_ns_ = 0, message_end_ns_ = 0, message_count_ = 0;
  std::vector<ChunkIndex> chunk_index_;
  ZSTD_CCtx* zstd_ = nullptr;
};

/// CRC-32 (ISO-HDLC, zlib's, the one MCAP uses) of [p, p + n), continuing from @p crc.
std::uint32_t crc32(std::uint32_t crc, const void* p, std::size_t n) noexcept;

}  // namespace zmpctl::mcap
