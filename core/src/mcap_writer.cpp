#include "mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace zmpctl::mcap {

namespace {

// Opcodes and magic of the MCAP specification, major version 0 ("\x89MCAP0\r\n").
constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : unsigned char {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kDataEnd = 0x0F,
};
// opcode (1) + record length (8) + channel_id (2) + sequence (4) + log_time (8) + publish_time (8)
constexpr std::size_t kMessageHeaderBytes = 31;
constexpr int kZstdLevel = 1;  // the fastest of zstd's levels: the writer keeps up with 1 kHz ticks

// Little-endian integers and the spec's String (uint32 length + bytes), appended in place:
// within a reserved capacity nothing here allocates.
void put_le(std::string& s, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void u8(std::string& s, std::uint64_t v) { put_le(s, v, 1); }
void u16(std::string& s, std::uint64_t v) { put_le(s, v, 2); }
void u32(std::string& s, std::uint64_t v) { put_le(s, v, 4); }
void u64(std::string& s, std::uint64_t v) { put_le(s, v, 8); }
void str(std::string& s, std::string_view v) {
  u32(s, v.size());
  s.append(v.data(), v.size());
}
void patch_u64(std::string& s, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}
// Start a record: opcode and a length to patch; returns where the length is.
std::size_t begin_record(std::string& s, Op op) {
  u8(s, op);
  const std::size_t at = s.size();
  u64(s, 0);
  return at;
}
void end_record(std::string& s, std::size_t at) { patch_u64(s, at, s.size() - at - 8); }

struct CrcTable {
  std::uint32_t t[256];
  CrcTable() {
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
  }
};
const CrcTable kCrc;

}  // namespace

std::uint32_t crc32(std::uint32_t crc, const void* p, std::size_t n) noexcept {
  const auto* b = static_cast<const unsigned char*>(p);
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = kCrc.t[(crc ^ b[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

McapWriter::McapWriter(std::size_t chunk_bytes, std::size_t max_message_bytes)
    : chunk_limit_(chunk_bytes), max_message_(max_message_bytes) {}

McapWriter::~McapWriter() {
  abandon();
  if (zstd_) ZSTD_freeCCtx(zstd_);
}

void McapWriter::open(const std::string& path) {
  abandon();
  path_ = path;
  error_.clear();
  offset_ = 0;
  data_crc_state_ = 0;
  schemas_.clear();
  channels_.clear();
  channel_schema_.clear();
  channel_counts_.clear();
  channel_sequence_.clear();
  chunk_index_.clear();
  chunk_index_.reserve(kReservedChunks);
  message_count_ = message_start_ns_ = message_end_ns_ = 0;
  // A chunk holds up to chunk_limit_ bytes plus the one message that crossed it.
  const std::size_t chunk_capacity = chunk_limit_ + max_message_ + kMessageHeaderBytes;
  chunk_.clear();
  chunk_.reserve(chunk_capacity);
  compressed_.resize(ZSTD_compressBound(chunk_capacity));
  entries_.clear();
  entries_.reserve(chunk_capacity / kMessageHeaderBytes + 1);
  // The chunk record (its fixed fields and the compression name) and one Message Index per
  // channel, each with every entry of the chunk in the worst case.
  out_.clear();
  out_.reserve(compressed_.size() + 64 + kMaxChannels * 15 + entries_.capacity() * 16);
  if (!zstd_) zstd_ = ZSTD_createCCtx();
  if (!zstd_) throw std::runtime_error("cannot write " + path_ + ": zstd context");
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  std::string head(reinterpret_cast<const char*>(kMagic), sizeof kMagic);
  const std::size_t at = begin_record(head, kHeader);
  str(head, "");  // profile: none of the well-known ones (ros1, ros2)
  str(head, "zmpctl");
  end_record(head, at);
  if (!write_out(head.data(), head.size())) throw std::runtime_error(error_);
}

bool McapWriter::write_out(const char* p, std::size_t n) {
  data_crc_state_ = crc32(data_crc_state_, p, n);
  offset_ += n;
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      if (error_.empty()) error_ = "error writing " + path_ + ": " + std::strerror(errno);
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& json_schema) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  std::string r;
  const std::size_t at = begin_record(r, kSchema);
  u16(r, id);
  str(r, name);
  str(r, "jsonschema");
  str(r, json_schema);  // data: uint32 length-prefixed bytes, the same layout as a String
  end_record(r, at);
  if (!write_out(r.data(), r.size())) throw std::runtime_error(error_);
  schemas_.push_back(std::move(r));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic) {
  if (channels_.size() >= kMaxChannels) throw std::logic_error("McapWriter: more than 16 channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  std::string r;
  const std::size_t at = begin_record(r, kChannel);
  u16(r, id);
  u16(r, schema_id);
  str(r, topic);
  str(r, "json");
  u32(r, 0);  // metadata: an empty map
  end_record(r, at);
  if (!write_out(r.data(), r.size())) throw std::runtime_error(error_);
  channels_.push_back(std::move(r));
  channel_schema_.push_back(schema_id);
  channel_counts_.push_back(0);
  channel_sequence_.push_back(0);
  return id;
}

MessageSlot McapWriter::begin_message(std::uint16_t channel, std::uint64_t log_time_ns) {
  if (chunk_.size() >= chunk_limit_) flush_chunk();
  if (chunk_.empty()) chunk_start_ns_ = log_time_ns;
  if (entries_.empty() || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (entries_.empty() || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  pending_start_ = chunk_.size();
  entries_.push_back({channel, log_time_ns, pending_start_});
  u8(chunk_, kMessage);
  u64(chunk_, 0);
  u16(chunk_, channel);
  u32(chunk_, channel_sequence_[channel - 1u]++);
  u64(chunk_, log_time_ns);
  u64(chunk_, log_time_ns);  // publish_time: the same tick
  const std::size_t payload = chunk_.size();
  chunk_.resize(payload + max_message_);  // within the reserved capacity
  if (message_count_ == 0 || log_time_ns < message_start_ns_) message_start_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > message_end_ns_) message_end_ns_ = log_time_ns;
  ++message_count_;
  ++channel_counts_[channel - 1u];
  return {chunk_.data() + payload, max_message_};
}

void McapWriter::commit(std::size_t size) noexcept {
  const std::size_t payload = pending_start_ + kMessageHeaderBytes;
  chunk_.resize(payload + size);
  patch_u64(chunk_, pending_start_ + 1, chunk_.size() - pending_start_ - 9);
}

bool McapWriter::flush_chunk() {
  if (entries_.empty() || fd_ < 0) return error_.empty();
  const std::size_t n =
      ZSTD_compressCCtx(zstd_, compressed_.data(), compressed_.size(), chunk_.data(), chunk_.size(), kZstdLevel);
  if (ZSTD_isError(n)) {
    if (error_.empty()) error_ = "error writing " + path_ + ": zstd: " + ZSTD_getErrorName(n);
    return false;
  }
  ChunkIndex ci{};
  ci.start_ns = chunk_start_ns_;
  ci.end_ns = chunk_end_ns_;
  ci.offset = offset_;
  ci.compressed = n;
  ci.uncompressed = chunk_.size();
  out_.clear();
  const std::size_t at = begin_record(out_, kChunk);
  u64(out_, chunk_start_ns_);
  u64(out_, chunk_end_ns_);
  u64(out_, chunk_.size());
  u32(out_, crc32(0, chunk_.data(), chunk_.size()));
  str(out_, "zstd");
  u64(out_, n);
  out_.append(compressed_.data(), n);
  end_record(out_, at);
  ci.length = out_.size();
  // One Message Index per channel with messages in this chunk: (log_time, offset) pairs in
  // the order written (log times never decrease within a channel).
  for (std::uint16_t c = 1; c <= channels_.size(); ++c) {
    std::size_t count = 0;
    for (const Entry& e : entries_) count += e.channel == c;
    if (count == 0) continue;
    ci.index_offset[c - 1u] = offset_ + out_.size();
    const std::size_t mi = begin_record(out_, kMessageIndex);
    u16(out_, c);
    u32(out_, count * 16);
    for (const Entry& e : entries_) {
      if (e.channel != c) continue;
      u64(out_, e.log_time_ns);
      u64(out_, e.offset);
    }
    end_record(out_, mi);
  }
  ci.message_index_length = out_.size() - ci.length;
  chunk_.clear();
  entries_.clear();
  chunk_index_.push_back(ci);
  return write_out(out_.data(), out_.size());
}

void McapWriter::finish(const std::string& metadata_name,
                        const std::vector<std::pair<std::string, std::string>>& metadata) {
  if (fd_ < 0) return;
  flush_chunk();
  std::string tail;
  std::uint64_t metadata_offset = 0, metadata_length = 0;
  if (!metadata.empty()) {
    metadata_offset = offset_;
    const std::size_t at = begin_record(tail, kMetadata);
    str(tail, metadata_name);
    std::string map;
    for (const auto& [k, v] : metadata) {
      str(map, k);
      str(map, v);
    }
    u32(tail, map.size());
    tail += map;
    end_record(tail, at);
    metadata_length = tail.size();
  }
  // Data End carries the CRC of everything before it (magic included).
  const std::uint32_t data_crc = crc32(data_crc_state_, tail.data(), tail.size());
  const std::size_t de = begin_record(tail, kDataEnd);
  u32(tail, data_crc);
  end_record(tail, de);
  const std::uint64_t summary_start = offset_ + tail.size();
  std::string summary;
  for (const auto& s : schemas_) summary += s;
  for (const auto& c : channels_) summary += c;
  {
    const std::size_t at = begin_record(summary, kStatistics);
    u64(summary, message_count_);
    u16(summary, schemas_.size());
    u32(summary, channels_.size());
    u32(summary, 0);  // attachments
    u32(summary, metadata.empty() ? 0 : 1);
    u32(summary, chunk_index_.size());
    u64(summary, message_start_ns_);
    u64(summary, message_end_ns_);
    u32(summary, channels_.size() * 10);
    for (std::uint16_t c = 1; c <= channels_.size(); ++c) {
      u16(summary, c);
      u64(summary, channel_counts_[c - 1u]);
    }
    end_record(summary, at);
  }
  for (const ChunkIndex& ci : chunk_index_) {
    const std::size_t at = begin_record(summary, kChunkIndex);
    u64(summary, ci.start_ns);
    u64(summary, ci.end_ns);
    u64(summary, ci.offset);
    u64(summary, ci.length);
    std::size_t with_index = 0;
    for (std::size_t c = 0; c < channels_.size(); ++c) with_index += ci.index_offset[c] != 0;
    u32(summary, with_index * 10);
    for (std::uint16_t c = 1; c <= channels_.size(); ++c) {
      if (ci.index_offset[c - 1u] == 0) continue;
      u16(summary, c);
      u64(summary, ci.index_offset[c - 1u]);
    }
    u64(summary, ci.message_index_length);
    str(summary, "zstd");
    u64(summary, ci.compressed);
    u64(summary, ci.uncompressed);
    end_record(summary, at);
  }
  if (!metadata.empty()) {
    const std::size_t at = begin_record(summary, kMetadataIndex);
    u64(summary, metadata_offset);
    u64(summary, metadata_length);
    str(summary, metadata_name);
    end_record(summary, at);
  }
  // Footer: summary_start, summary_offset_start (0: no summary offset section), summary_crc
  // over the summary section and the footer's fields before it.
  std::string footer;
  u8(footer, kFooter);
  u64(footer, 20);
  u64(footer, summary_start);
  u64(footer, 0);
  std::uint32_t crc = crc32(0, summary.data(), summary.size());
  crc = crc32(crc, footer.data(), footer.size());
  u32(footer, crc);
  footer.append(reinterpret_cast<const char*>(kMagic), sizeof kMagic);
  tail += summary;
  tail += footer;
  const bool ok = write_out(tail.data(), tail.size()) && error_.empty();
  if (::fsync(fd_) != 0 && errno != EINVAL && error_.empty())
    error_ = "error writing " + path_ + ": " + std::strerror(errno);
  if (::close(fd_) != 0 && error_.empty()) error_ = "error writing " + path_ + ": " + std::strerror(errno);
  fd_ = -1;
  if (!ok || !error_.empty()) throw std::runtime_error(error_.empty() ? "error writing " + path_ : error_);
}

void McapWriter::abandon() noexcept {
  if (fd_ < 0) return;
  flush_chunk();
  ::close(fd_);
  fd_ = -1;
}

}  // namespace zmpctl::mcap
