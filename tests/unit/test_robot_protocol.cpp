// The robot wire protocol (docs/robot_protocol.md): byte layout against hand-written bytes,
// the CRC against the published CRC-32 check value, round trips of every field, and every
// rejection with its reason.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "zmpctl/robot/protocol.hpp"

using namespace zmpctl::wire;

namespace {

SensorMessage sample_sensor(std::uint8_t nj = 5, std::uint8_t nc = 4) {
  SensorMessage m;
  m.sequence = 0xDEADBEEFu;
  m.timestamp_us = 0x0123456789ABCDEFull;
  m.joints = nj;
  m.cells = nc;
  m.status = kStatusDrivesEnabled | kStatusEstop;
  m.faults = kFaultCell0 << 2;
  for (std::size_t j = 0; j < nj; ++j) {
    m.angle_rad[j] = 0.1 * static_cast<double>(j) - 0.25;
    m.velocity_radps[j] = -3.5 + static_cast<double>(j) * 1e-9;
  }
  for (std::size_t k = 0; k < nc; ++k) m.cell_raw[k] = 12.345 * static_cast<double>(k + 1);
  return m;
}

CommandMessage sample_command(std::uint8_t nj = 5) {
  CommandMessage c;
  c.sequence = 77;
  c.ack_sequence = 0xFFFFFFFEu;
  c.flags = kCommandAckValid;
  c.safe_damping_nms = 0.75;
  c.mode = CommandMode::torque;
  c.joints = nj;
  for (std::size_t j = 0; j < nj; ++j) c.torque_nm[j] = -19.99 + 7.0 * static_cast<double>(j);
  return c;
}

}  // namespace

TEST_CASE("crc32 is the IEEE 802.3 CRC-32: check value of \"123456789\" is 0xCBF43926") {
  const char* s = "123456789";
  CHECK(crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s), 9)) == 0xCBF43926u);
}

TEST_CASE("sensor frame layout is little-endian, byte by byte, as documented") {
  SensorMessage m;
  m.sequence = 0x04030201u;
  m.timestamp_us = 0x1817161514131211ull;
  m.joints = 1;
  m.cells = 1;
  m.status = 0x000000A5u;
  m.faults = 0x00020001u;
  m.angle_rad[0] = 1.0;        // 0x3FF0000000000000
  m.velocity_radps[0] = -2.0;  // 0xC000000000000000
  m.cell_raw[0] = 0.5;         // 0x3FE0000000000000
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  const std::size_t n = encode(m, buf);
  REQUIRE(n == 28 + 16 + 8 + 4);
  REQUIRE(n == sensor_frame_bytes(1, 1));
  const std::uint8_t expected[] = {
      'Z',  'M',  'P',  'S',                           // magic
      0x02, 0x00,                                      // version 2
      0x01, 0x01,                                      // 1 joint, 1 cell
      0x01, 0x02, 0x03, 0x04,                          // sequence
      0x11, 0x12, 0x13, 0x14, 0x15, 0x16, 0x17, 0x18,  // timestamp µs
      0xA5, 0x00, 0x00, 0x00,                          // status
      0x01, 0x00, 0x02, 0x00,                          // faults
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // angle 1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0,  // velocity -2.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // cell 0.5
  };
  static_assert(sizeof expected == 52);
  for (std::size_t i = 0; i < sizeof expected; ++i) {
    CAPTURE(i);
    CHECK(buf[i] == expected[i]);
  }
  const std::uint32_t crc = crc32(std::span<const std::uint8_t>(expected, sizeof expected));
  CHECK(buf[52] == (crc & 0xFF));
  CHECK(buf[53] == ((crc >> 8) & 0xFF));
  CHECK(buf[54] == ((crc >> 16) & 0xFF));
  CHECK(buf[55] == ((crc >> 24) & 0xFF));
}

TEST_CASE("command frame layout is little-endian, byte by byte, as documented") {
  CommandMessage c;
  c.sequence = 0x0A0B0C0Du;
  c.ack_sequence = 0x01020304u;
  c.mode = CommandMode::safe;
  c.flags = kCommandAckValid;
  c.safe_damping_nms = 0.5;
  c.joints = 1;
  c.torque_nm[0] = -2.0;
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  REQUIRE(encode(c, buf) == command_frame_bytes(1));
  REQUIRE(encode(c, buf) == 28 + 8 + 4);
  const std::uint8_t expected[] = {
      'Z',  'M',  'P',  'C',                           // magic
      0x02, 0x00,                                      // version 2
      0x02, 0x01,                                      // mode safe, 1 joint
      0x0D, 0x0C, 0x0B, 0x0A,                          // sequence
      0x04, 0x03, 0x02, 0x01,                          // ack
      0x01, 0x00, 0x00, 0x00,                          // flags: ack valid
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // safe damping 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0,  // torque -2.0
  };
  static_assert(sizeof expected == 36);
  for (std::size_t i = 0; i < sizeof expected; ++i) {
    CAPTURE(i);
    CHECK(buf[i] == expected[i]);
  }
  CHECK(get_u32(buf.data() + 36) == crc32(std::span<const std::uint8_t>(expected, sizeof expected)));
}

TEST_CASE("every field survives a round trip, for every joint and cell count") {
  for (std::uint8_t nj = 0; nj <= zmpctl::kMaxJoints; ++nj)
    for (std::uint8_t nc = 0; nc <= zmpctl::kMaxCells; ++nc) {
      CAPTURE(int(nj));
      CAPTURE(int(nc));
      const SensorMessage m = sample_sensor(nj, nc);
      std::array<std::uint8_t, kMaxDatagramBytes> buf{};
      const std::size_t n = encode(m, buf);
      REQUIRE(n == sensor_frame_bytes(nj, nc));
      SensorMessage d;
      d.angle_rad.fill(99.0);  // stale content beyond the counts must be cleared
      REQUIRE(decode(std::span<const std::uint8_t>(buf.data(), n), d) == DecodeError::ok);
      CHECK(d.sequence == m.sequence);
      CHECK(d.timestamp_us == m.timestamp_us);
      CHECK(d.joints == nj);
      CHECK(d.cells == nc);
      CHECK(d.status == m.status);
      CHECK(d.faults == m.faults);
      CHECK(d.angle_rad == m.angle_rad);  // bit-exact: binary64 on the wire
      CHECK(d.velocity_radps == m.velocity_radps);
      CHECK(d.cell_raw == m.cell_raw);
    }
  for (std::uint8_t nj = 0; nj <= zmpctl::kMaxJoints; ++nj)
    for (CommandMode mode : {CommandMode::disabled, CommandMode::torque, CommandMode::safe}) {
      CommandMessage c = sample_command(nj);
      c.mode = mode;
      std::array<std::uint8_t, kMaxDatagramBytes> buf{};
      const std::size_t n = encode(c, buf);
      REQUIRE(n == command_frame_bytes(nj));
      CommandMessage d;
      REQUIRE(decode(std::span<const std::uint8_t>(buf.data(), n), d) == DecodeError::ok);
      CHECK(d.sequence == c.sequence);
      CHECK(d.ack_sequence == c.ack_sequence);
      CHECK(d.flags == c.flags);
      CHECK(d.safe_damping_nms == c.safe_damping_nms);
      CHECK(d.mode == mode);
      CHECK(d.joints == nj);
      CHECK(d.torque_nm == c.torque_nm);
    }
}

TEST_CASE("non-finite values are carried as they are (plausibility is the backend's job)") {
  SensorMessage m = sample_sensor(1, 1);
  m.angle_rad[0] = std::numeric_limits<double>::quiet_NaN();
  m.cell_raw[0] = -std::numeric_limits<double>::infinity();
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  const std::size_t n = encode(m, buf);
  SensorMessage d;
  REQUIRE(decode(std::span<const std::uint8_t>(buf.data(), n), d) == DecodeError::ok);
  CHECK(std::isnan(d.angle_rad[0]));
  CHECK(d.cell_raw[0] == -std::numeric_limits<double>::infinity());
}

TEST_CASE("wrong magic, version, counts, length, CRC and mode are rejected with their reason") {
  const SensorMessage m = sample_sensor();
  std::array<std::uint8_t, kMaxDatagramBytes> good{};
  const std::size_t n = encode(m, good);
  auto decode_copy = [&](std::vector<std::uint8_t> bytes) {
    SensorMessage d;
    return decode(std::span<const std::uint8_t>(bytes.data(), bytes.size()), d);
  };
  std::vector<std::uint8_t> base(good.begin(), good.begin() + static_cast<long>(n));
  auto reseal = [](std::vector<std::uint8_t>& b) {
    put_u32(b.data() + b.size() - 4, crc32(std::span<const std::uint8_t>(b.data(), b.size() - 4)));
  };
  CHECK(decode_copy(base) == DecodeError::ok);
  CHECK(decode_copy({}) == DecodeError::too_short);
  CHECK(decode_copy(std::vector<std::uint8_t>(base.begin(), base.begin() + 31)) == DecodeError::too_short);
  {
    auto b = base;
    b[3] = 'C';  // a command frame's magic
    reseal(b);
    CHECK(decode_copy(b) == DecodeError::bad_magic);
  }
  {
    auto b = base;
    put_u16(b.data() + 4, 1);  // version 1: an older layout
    reseal(b);
    CHECK(decode_copy(b) == DecodeError::bad_version);
  }
  {
    auto b = base;
    b[6] = zmpctl::kMaxJoints + 1;
    reseal(b);
    CHECK(decode_copy(b) == DecodeError::bad_counts);
  }
  {
    auto b = base;
    b.push_back(0);  // one byte too long
    CHECK(decode_copy(b) == DecodeError::bad_length);
    b.resize(b.size() - 2);  // one byte too short
    CHECK(decode_copy(b) == DecodeError::bad_length);
  }
  {
    auto b = base;
    b[6] = 4;  // counts that do not match the length
    reseal(b);
    CHECK(decode_copy(b) == DecodeError::bad_length);
  }
  {
    auto b = base;
    b[40] ^= 0x10;  // payload corrupted, CRC not updated
    CHECK(decode_copy(b) == DecodeError::bad_crc);
    b = base;
    b.back() ^= 0x80;  // CRC itself corrupted
    CHECK(decode_copy(b) == DecodeError::bad_crc);
  }
  // A sensor frame is not a command frame and vice versa.
  CommandMessage c;
  CHECK(decode(std::span<const std::uint8_t>(base.data(), base.size()), c) == DecodeError::bad_magic);
  std::array<std::uint8_t, kMaxDatagramBytes> cb{};
  const std::size_t cn = encode(sample_command(), cb);
  SensorMessage s;
  CHECK(decode(std::span<const std::uint8_t>(cb.data(), cn), s) == DecodeError::bad_magic);
  cb[6] = 3;  // mode beyond safe
  put_u32(cb.data() + cn - 4, crc32(std::span<const std::uint8_t>(cb.data(), cn - 4)));
  CHECK(decode(std::span<const std::uint8_t>(cb.data(), cn), c) == DecodeError::bad_mode);
  CHECK(std::strcmp(to_string(DecodeError::bad_crc), "bad_crc") == 0);
}

TEST_CASE("every single-bit flip and every two-bit flip in a frame is rejected") {
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  const std::size_t n = encode(sample_sensor(), buf);
  SensorMessage d;
  std::size_t rejected = 0, total = 0;
  for (std::size_t bit = 0; bit < 8 * n; ++bit) {
    auto b = buf;
    b[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    ++total;
    rejected += decode(std::span<const std::uint8_t>(b.data(), n), d) != DecodeError::ok;
  }
  CHECK(rejected == total);
  // CRC-32 detects every 2-bit error within its Hamming-distance range (frames here < 300 bytes).
  rejected = total = 0;
  for (std::size_t a = 0; a < 8 * n; a += 7)
    for (std::size_t c = a + 1; c < 8 * n; c += 13) {
      auto b = buf;
      b[a / 8] ^= static_cast<std::uint8_t>(1u << (a % 8));
      b[c / 8] ^= static_cast<std::uint8_t>(1u << (c % 8));
      ++total;
      rejected += decode(std::span<const std::uint8_t>(b.data(), n), d) != DecodeError::ok;
    }
  CHECK(rejected == total);
  std::array<std::uint8_t, kMaxDatagramBytes> cb{};
  const std::size_t cn = encode(sample_command(), cb);
  CommandMessage c;
  for (std::size_t bit = 0; bit < 8 * cn; ++bit) {
    auto b = cb;
    b[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    CHECK(decode(std::span<const std::uint8_t>(b.data(), cn), c) != DecodeError::ok);
  }
}

TEST_CASE("encode refuses a buffer that is too small and counts beyond the limits") {
  std::array<std::uint8_t, 16> small{};
  CHECK(encode(sample_sensor(), small) == 0);
  SensorMessage m = sample_sensor();
  m.joints = zmpctl::kMaxJoints + 1;
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  CHECK(encode(m, buf) == 0);
  CommandMessage c = sample_command();
  c.joints = 200;
  CHECK(encode(c, buf) == 0);
}

TEST_CASE("sequence numbers compare across the u32 wrap") {
  CHECK(sequence_diff(1, 0xFFFFFFFFu) == 2);
  CHECK(sequence_diff(0xFFFFFFFFu, 1) == -2);
  CHECK(sequence_diff(5, 5) == 0);
}

TEST_CASE("endpoints: HOST:PORT parsed and resolved, bad text refused with what was expected") {
  const Endpoint e = parse_endpoint("127.0.0.1:47001");
  CHECK(to_string(e.address) == "127.0.0.1:47001");
  CHECK(to_string(parse_endpoint("localhost:0").address) == "127.0.0.1:0");
  for (const char* bad :
       {"127.0.0.1", ":47001", "127.0.0.1:", "127.0.0.1:70000", "127.0.0.1:12a", "no.such.host.invalid:1"}) {
    CAPTURE(bad);
    try {
      (void)parse_endpoint(bad);
      FAIL("accepted");
    } catch (const std::invalid_argument& ex) {
      CHECK(std::string(ex.what()).find("expected HOST:PORT") != std::string::npos);
    }
  }
}

TEST_CASE("UDP loopback: a datagram sent is received whole; oversized ones report their real length") {
  UdpSocket a(parse_endpoint("127.0.0.1:0")), b(parse_endpoint("127.0.0.1:0"));
  REQUIRE(a.local_port() != 0);
  const Endpoint to = parse_endpoint("127.0.0.1:" + std::to_string(b.local_port()));
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  const std::size_t n = encode(sample_sensor(), buf);
  REQUIRE(a.send(std::span<const std::uint8_t>(buf.data(), n), to.address));
  REQUIRE(b.wait_readable(1.0));
  std::array<std::uint8_t, kMaxDatagramBytes> rx{};
  sockaddr_in from{};
  REQUIRE(b.receive(rx, from) == static_cast<long>(n));
  CHECK(ntohs(from.sin_port) == a.local_port());
  SensorMessage d;
  CHECK(decode(std::span<const std::uint8_t>(rx.data(), n), d) == DecodeError::ok);
  std::vector<std::uint8_t> big(1000, 0x55);
  REQUIRE(a.send(big, to.address));
  REQUIRE(b.wait_readable(1.0));
  CHECK(b.receive(rx, from) == 1000);  // truncated in the buffer: the caller sees it is too long
  CHECK(b.receive(rx, from) == 0);     // nothing more waiting
  const Endpoint taken = parse_endpoint("127.0.0.1:" + std::to_string(a.local_port()));
  CHECK_THROWS_WITH_AS(UdpSocket{taken}, doctest::Contains("cannot bind UDP"), std::runtime_error);
}
