#pragma once
/// @file Reading back the messages of an MCAP file as McapLog writes them (zstd or uncompressed
/// chunks, or messages outside chunks), record by record from the start, so that a file without
/// its summary (a killed run's) reads up to its last whole chunk. For `zmpctl convert`; the
/// tests check the writer with an independent reader (@mcap/core), not with this one.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace zmpctl::mcap {

struct ReadMessage {
  std::uint64_t log_time_ns = 0;
  std::string data;
};

struct ReadFile {
  std::map<std::string, std::vector<ReadMessage>> by_topic;            ///< messages in file order
  std::map<std::string, std::map<std::string, std::string>> metadata;  ///< name → key → value
  bool complete = false;                                               ///< the footer was reached
};

/// Read @p path. Throws std::runtime_error naming the file and the offset of a malformed record.
ReadFile read_file(const std::string& path);

}  // namespace zmpctl::mcap
