#include "mcap_reader.hpp"

#include <zstd.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace zmpctl::mcap {

namespace {

constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// A bounded little-endian cursor over a record's content: a read past its end throws.
struct Cursor {
  const char* p;
  const char* end;
  const std::string* file;
  std::uint64_t base;  // offset of p in the file (for messages)
  std::uint64_t le(int bytes) {
    need(static_cast<std::size_t>(bytes));
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
    p += bytes;
    return v;
  }
  std::string str() {
    const auto n = static_cast<std::size_t>(le(4));
    need(n);
    std::string s(p, n);
    p += n;
    return s;
  }
  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end - p) < n)
      throw std::runtime_error(*file + ": a malformed MCAP record (a field runs past its record's end)");
  }
};

struct State {
  std::map<std::uint16_t, std::string> topics;
  ReadFile out;
};

// The records of [p, end): those inside a chunk, or the file's data section. Returns false at
// the footer. A record cut short (a killed writer) ends the reading.
bool records(const char* p, const char* end, const std::string& file, State& st, bool in_chunk) {
  while (end - p >= 9) {
    const auto op = static_cast<unsigned char>(*p);
    Cursor len{p + 1, end, &file, 0};
    const std::uint64_t n = len.le(8);
    if (static_cast<std::uint64_t>(end - (p + 9)) < n) return true;  // cut short: what follows is lost
    Cursor c{p + 9, p + 9 + n, &file, 0};
    switch (op) {
      case 0x04: {  // Channel
        const auto id = static_cast<std::uint16_t>(c.le(2));
        c.le(2);
        st.topics[id] = c.str();
        break;
      }
      case 0x05: {  // Message
        const auto ch = static_cast<std::uint16_t>(c.le(2));
        c.le(4);
        ReadMessage m;
        m.log_time_ns = c.le(8);
        c.le(8);
        m.data.assign(c.p, c.end);
        const auto t = st.topics.find(ch);
        if (t == st.topics.end()) throw std::runtime_error(file + ": a message on an unknown channel");
        st.out.by_topic[t->second].push_back(std::move(m));
        break;
      }
      case 0x06: {  // Chunk
        if (in_chunk) throw std::runtime_error(file + ": a chunk inside a chunk");
        c.le(8);
        c.le(8);
        const std::uint64_t size = c.le(8);
        c.le(4);
        const std::string compression = c.str();
        const std::uint64_t clen = c.le(8);
        c.need(static_cast<std::size_t>(clen));
        if (compression.empty()) {
          records(c.p, c.p + clen, file, st, true);
        } else if (compression == "zstd") {
          std::string raw(static_cast<std::size_t>(size), '\0');
          const std::size_t got = ZSTD_decompress(raw.data(), raw.size(), c.p, static_cast<std::size_t>(clen));
          if (ZSTD_isError(got) || got != size)
            throw std::runtime_error(file + ": a chunk that zstd cannot decompress");
          records(raw.data(), raw.data() + raw.size(), file, st, true);
        } else {
          throw std::runtime_error(file + ": chunks compressed with \"" + compression +
                                   "\"; this reader knows zstd and none");
        }
        break;
      }
      case 0x0C: {  // Metadata
        const std::string name = c.str();
        const std::uint64_t bytes = c.le(4);
        const char* stop = c.p + bytes;
        c.need(static_cast<std::size_t>(bytes));
        auto& m = st.out.metadata[name];
        while (c.p < stop) {
          std::string k = c.str();
          m[k] = c.str();
        }
        break;
      }
      case 0x0F:  // Data End: the summary section repeats what was read
        return false;
      case 0x02:  // Footer
        return false;
      default:
        break;  // Header, Schema, indexes, statistics: not needed to read the messages back
    }
    p += 9 + n;
  }
  return true;
}

}  // namespace

ReadFile read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw std::runtime_error(path + ": not an MCAP file (no \\x89MCAP0 magic)");
  State st;
  const bool open_ended = records(bytes.data() + 8, bytes.data() + bytes.size(), path, st, false);
  st.out.complete = !open_ended;
  return std::move(st.out);
}

}  // namespace zmpctl::mcap
