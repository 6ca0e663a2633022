#pragma once
/// @file The robot's UDP wire protocol (docs/robot_protocol.md): a sensor frame from the
/// robot's I/O computer to the host, a command frame from the host to the robot.
///
/// Every field is little-endian and encoded byte by byte (never a struct memcpy), floats are
/// IEEE-754 binary64. Each datagram ends with the CRC-32 (IEEE 802.3, as boost::crc_32_type)
/// of all bytes before it. Units: rad, rad/s, N·m, µs; load cells carry the raw reading of
/// the cell (calibrated to N by the host, sims/robot). Encoding and decoding never allocate
/// and never throw; a rejected datagram says why (DecodeError).
#include <netinet/in.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "zmpctl/types/limits.hpp"

namespace zmpctl::wire {

/// "ZMPS" and "ZMPC" as the first four bytes on the wire (u32 little-endian values).
inline constexpr std::uint32_t kSensorMagic = 0x53504D5Au;
inline constexpr std::uint32_t kCommandMagic = 0x43504D5Au;
/// Bumped on any change of layout or meaning; a decoder accepts only its own version.
inline constexpr std::uint16_t kProtocolVersion = 2;  // 2: command flags and safe damping gain

inline constexpr std::size_t kSensorHeaderBytes = 28;
inline constexpr std::size_t kCommandHeaderBytes = 28;
inline constexpr std::size_t kCrcBytes = 4;

/// Datagram size of a sensor frame with @p joints encoders and @p cells load cells.
constexpr std::size_t sensor_frame_bytes(std::size_t joints, std::size_t cells) noexcept {
  return kSensorHeaderBytes + 16 * joints + 8 * cells + kCrcBytes;
}
/// Datagram size of a command frame for @p joints joints.
constexpr std::size_t command_frame_bytes(std::size_t joints) noexcept {
  return kCommandHeaderBytes + 8 * joints + kCrcBytes;
}
inline constexpr std::size_t kMaxSensorFrameBytes = sensor_frame_bytes(kMaxJoints, kMaxCells);
inline constexpr std::size_t kMaxCommandFrameBytes = command_frame_bytes(kMaxJoints);
/// Receive buffers are this large so that an oversized datagram is seen as too long.
inline constexpr std::size_t kMaxDatagramBytes = 512;

/// Status bits of a sensor frame (informational state of the I/O computer).
enum SensorStatusBit : std::uint32_t {
  kStatusDrivesEnabled = 1u << 0,   ///< motor drives powered and applying torque
  kStatusSafeMode = 1u << 1,        ///< the robot is in its safe behaviour
  kStatusCommandTimeout = 1u << 2,  ///< the robot's own watchdog: no valid command lately
  kStatusEstop = 1u << 3,           ///< emergency stop pressed
};
/// Fault bits of a sensor frame: bit j = encoder of joint j, bit 8 + k = load cell k,
/// bit 16 = a drive, bit 17 = power. Any set bit is a fault the host must act on.
inline constexpr std::uint32_t kFaultEncoder0 = 1u << 0;
inline constexpr std::uint32_t kFaultCell0 = 1u << 8;
inline constexpr std::uint32_t kFaultDrive = 1u << 16;
inline constexpr std::uint32_t kFaultPower = 1u << 17;

/// A sensor frame as on the wire (raw, uncalibrated readings).
struct SensorMessage {
  std::uint32_t sequence = 0;                       ///< +1 per frame sent, wraps
  std::uint64_t timestamp_us = 0;                   ///< robot clock at the measurement, µs
  std::uint8_t joints = 0;                          ///< number of encoders (≤ kMaxJoints)
  std::uint8_t cells = 0;                           ///< number of load cells (≤ kMaxCells)
  std::uint32_t status = 0;                         ///< SensorStatusBit set
  std::uint32_t faults = 0;                         ///< fault bits (see kFault*)
  std::array<double, kMaxJoints> angle_rad{};       ///< encoder angle, raw (before offset / direction)
  std::array<double, kMaxJoints> velocity_radps{};  ///< encoder velocity, raw direction
  std::array<double, kMaxCells> cell_raw{};         ///< load-cell reading, raw units
};

enum class CommandMode : std::uint8_t { disabled = 0, torque = 1, safe = 2 };

/// Flag bits of a command frame.
enum CommandFlagBit : std::uint32_t {
  /// ack_sequence is meaningful: the host has accepted at least one sensor frame. Without it
  /// (the first commands of the dry read) ack_sequence is 0 and acknowledges nothing.
  kCommandAckValid = 1u << 0,
};

/// A command frame as on the wire.
struct CommandMessage {
  std::uint32_t sequence = 0;      ///< +1 per frame sent, wraps
  std::uint32_t ack_sequence = 0;  ///< sequence of the newest sensor frame the host had used
  std::uint32_t flags = 0;         ///< CommandFlagBit set
  /// Safe mode's damping gain d ≥ 0, N·m·s/rad: in `safe` the robot applies τ_raw = −d·θ'_raw
  /// per joint (0: zero torque). Carried in every frame; meaningful in `safe`.
  double safe_damping_nms = 0.0;
  CommandMode mode = CommandMode::disabled;
  std::uint8_t joints = 0;                     ///< number of torques (≤ kMaxJoints)
  std::array<double, kMaxJoints> torque_nm{};  ///< joint torques in the robot's (raw) direction
};

/// Why a datagram was rejected; ok if accepted.
enum class DecodeError : std::uint8_t {
  ok = 0,
  too_short,    ///< shorter than a header plus CRC
  bad_magic,    ///< not a frame of this kind
  bad_version,  ///< another protocol version
  bad_counts,   ///< joint or cell count beyond the limits
  bad_length,   ///< length does not match the counts
  bad_crc,      ///< CRC-32 mismatch (corrupted in transit)
  bad_mode,     ///< command mode not one of disabled / torque / safe
  kCount
};

/// Short stable name, static storage.
const char* to_string(DecodeError e) noexcept;

/// CRC-32 (boost::crc_32_type: poly 0x04C11DB7 reflected, init and final xor 0xFFFFFFFF).
std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;

/// Encode into @p out; returns the number of bytes written, 0 if @p out is too small or the
/// counts exceed the limits.
std::size_t encode(const SensorMessage& m, std::span<std::uint8_t> out) noexcept;
std::size_t encode(const CommandMessage& m, std::span<std::uint8_t> out) noexcept;

/// Decode a whole datagram. On error @p out is unspecified.
DecodeError decode(std::span<const std::uint8_t> in, SensorMessage& out) noexcept;
DecodeError decode(std::span<const std::uint8_t> in, CommandMessage& out) noexcept;

/// Little-endian primitives (exposed for tests and tools).
void put_u16(std::uint8_t* p, std::uint16_t v) noexcept;
void put_u32(std::uint8_t* p, std::uint32_t v) noexcept;
void put_u64(std::uint8_t* p, std::uint64_t v) noexcept;
void put_f64(std::uint8_t* p, double v) noexcept;
std::uint16_t get_u16(const std::uint8_t* p) noexcept;
std::uint32_t get_u32(const std::uint8_t* p) noexcept;
std::uint64_t get_u64(const std::uint8_t* p) noexcept;
double get_f64(const std::uint8_t* p) noexcept;

/// Signed distance a − b of wrapping u32 sequence numbers (> 0: a is newer).
constexpr std::int32_t sequence_diff(std::uint32_t a, std::uint32_t b) noexcept {
  return static_cast<std::int32_t>(a - b);
}

// ---- Transport: IPv4 UDP endpoints, used by the robot backend and by `zmpctl emulate` ----

/// A resolved IPv4 endpoint and the text it came from.
struct Endpoint {
  sockaddr_in address{};
  std::string text;  ///< "HOST:PORT" as given
};

/// Parse and resolve "HOST:PORT" (HOST a dotted IPv4 address or a name; PORT 0..65535, 0 = any).
/// Throws std::invalid_argument naming what was expected and found.
Endpoint parse_endpoint(const std::string& text);
/// "a.b.c.d:port" of @p a (for messages).
std::string to_string(const sockaddr_in& a);
/// Same address and port.
bool same_endpoint(const sockaddr_in& a, const sockaddr_in& b) noexcept;

/// A non-blocking UDP socket bound to a local endpoint. Set-up throws std::runtime_error;
/// send / receive / wait never allocate and never throw.
class UdpSocket {
 public:
  UdpSocket() = default;
  /// Bind to @p local (port 0: the kernel picks one, see local_port()).
  explicit UdpSocket(const Endpoint& local);
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  bool is_open() const noexcept { return fd_ >= 0; }
  std::uint16_t local_port() const noexcept;
  /// One datagram into @p buffer. Returns its full length (which may exceed the buffer: the
  /// datagram was truncated), 0 if nothing is waiting, −1 on a socket error.
  long receive(std::span<std::uint8_t> buffer, sockaddr_in& from) noexcept;
  /// Send one datagram; false if the kernel refused it (e.g. buffer full).
  bool send(std::span<const std::uint8_t> bytes, const sockaddr_in& to) noexcept;
  /// Wait until a datagram is waiting or @p timeout_s passed; true if readable.
  bool wait_readable(double timeout_s) noexcept;
  void close() noexcept;

 private:
  int fd_ = -1;
};

}  // namespace zmpctl::wire
