#include "zmpctl/robot/protocol.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/crc.hpp>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace zmpctl::wire {

const char* to_string(DecodeError e) noexcept {
  switch (e) {
    case DecodeError::ok:
      return "ok";
    case DecodeError::too_short:
      return "too_short";
    case DecodeError::bad_magic:
      return "bad_magic";
    case DecodeError::bad_version:
      return "bad_version";
    case DecodeError::bad_counts:
      return "bad_counts";
    case DecodeError::bad_length:
      return "bad_length";
    case DecodeError::bad_crc:
      return "bad_crc";
    case DecodeError::bad_mode:
      return "bad_mode";
    case DecodeError::kCount:
      break;
  }
  return "unknown";
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_f64(std::uint8_t* p, double v) noexcept { put_u64(p, std::bit_cast<std::uint64_t>(v)); }
std::uint16_t get_u16(const std::uint8_t* p) noexcept { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t get_u64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
double get_f64(const std::uint8_t* p) noexcept { return std::bit_cast<double>(get_u64(p)); }

namespace {

void seal(std::uint8_t* p, std::size_t body) noexcept {
  put_u32(p + body, crc32(std::span<const std::uint8_t>(p, body)));
}

// Checks common to both frame kinds, in the order a reader would want the reason.
DecodeError check_envelope(std::span<const std::uint8_t> in, std::size_t header, std::uint32_t magic) noexcept {
  if (in.size() < header + kCrcBytes) return DecodeError::too_short;
  if (get_u32(in.data()) != magic) return DecodeError::bad_magic;
  if (get_u16(in.data() + 4) != kProtocolVersion) return DecodeError::bad_version;
  return DecodeError::ok;
}

DecodeError check_crc(std::span<const std::uint8_t> in) noexcept {
  const std::size_t body = in.size() - kCrcBytes;
  return get_u32(in.data() + body) == crc32(in.first(body)) ? DecodeError::ok : DecodeError::bad_crc;
}

}  // namespace

std::size_t encode(const SensorMessage& m, std::span<std::uint8_t> out) noexcept {
  if (m.joints > kMaxJoints || m.cells > kMaxCells) return 0;
  const std::size_t n = sensor_frame_bytes(m.joints, m.cells);
  if (out.size() < n) return 0;
  std::uint8_t* p = out.data();
  put_u32(p + 0, kSensorMagic);
  put_u16(p + 4, kProtocolVersion);
  p[6] = m.joints;
  p[7] = m.cells;
  put_u32(p + 8, m.sequence);
  put_u64(p + 12, m.timestamp_us);
  put_u32(p + 20, m.status);
  put_u32(p + 24, m.faults);
  std::size_t o = kSensorHeaderBytes;
  for (std::size_t j = 0; j < m.joints; ++j, o += 8) put_f64(p + o, m.angle_rad[j]);
  for (std::size_t j = 0; j < m.joints; ++j, o += 8) put_f64(p + o, m.velocity_radps[j]);
  for (std::size_t k = 0; k < m.cells; ++k, o += 8) put_f64(p + o, m.cell_raw[k]);
  seal(p, o);
  return n;
}

std::size_t encode(const CommandMessage& m, std::span<std::uint8_t> out) noexcept {
  if (m.joints > kMaxJoints) return 0;
  const std::size_t n = command_frame_bytes(m.joints);
  if (out.size() < n) return 0;
  std::uint8_t* p = out.data();
  put_u32(p + 0, kCommandMagic);
  put_u16(p + 4, kProtocolVersion);
  p[6] = static_cast<std::uint8_t>(m.mode);
  p[7] = m.joints;
  put_u32(p + 8, m.sequence);
  put_u32(p + 12, m.ack_sequence);
  put_u32(p + 16, m.flags);
  put_f64(p + 20, m.safe_damping_nms);
  std::size_t o = kCommandHeaderBytes;
  for (std::size_t j = 0; j < m.joints; ++j, o += 8) put_f64(p + o, m.torque_nm[j]);
  seal(p, o);
  return n;
}

DecodeError decode(std::span<const std::uint8_t> in, SensorMessage& out) noexcept {
  if (const DecodeError e = check_envelope(in, kSensorHeaderBytes, kSensorMagic); e != DecodeError::ok) return e;
  const std::uint8_t* p = in.data();
  const std::uint8_t nj = p[6], nc = p[7];
  if (nj > kMaxJoints || nc > kMaxCells) return DecodeError::bad_counts;
  if (in.size() != sensor_frame_bytes(nj, nc)) return DecodeError::bad_length;
  if (const DecodeError e = check_crc(in); e != DecodeError::ok) return e;
  out.joints = nj;
  out.cells = nc;
  out.sequence = get_u32(p + 8);
  out.timestamp_us = get_u64(p + 12);
  out.status = get_u32(p + 20);
  out.faults = get_u32(p + 24);
  std::size_t o = kSensorHeaderBytes;
  for (std::size_t j = 0; j < nj; ++j, o += 8) out.angle_rad[j] = get_f64(p + o);
  for (std::size_t j = 0; j < nj; ++j, o += 8) out.velocity_radps[j] = get_f64(p + o);
  for (std::size_t k = 0; k < nc; ++k, o += 8) out.cell_raw[k] = get_f64(p + o);
  for (std::size_t j = nj; j < kMaxJoints; ++j) out.angle_rad[j] = out.velocity_radps[j] = 0.0;
  for (std::size_t k = nc; k < kMaxCells; ++k) out.cell_raw[k] = 0.0;
  return DecodeError::ok;
}

DecodeError decode(std::span<const std::uint8_t> in, CommandMessage& out) noexcept {
  if (const DecodeError e = check_envelope(in, kCommandHeaderBytes, kCommandMagic); e != DecodeError::ok) return e;
  const std::uint8_t* p = in.data();
  const std::uint8_t nj = p[7];
  if (nj > kMaxJoints) return DecodeError::bad_counts;
  if (in.size() != command_frame_bytes(nj)) return DecodeError::bad_length;
  if (const DecodeError e = check_crc(in); e != DecodeError::ok) return e;
  if (p[6] > static_cast<std::uint8_t>(CommandMode::safe)) return DecodeError::bad_mode;
  out.mode = static_cast<CommandMode>(p[6]);
  out.joints = nj;
  out.sequence = get_u32(p + 8);
  out.ack_sequence = get_u32(p + 12);
  out.flags = get_u32(p + 16);
  out.safe_damping_nms = get_f64(p + 20);
  std::size_t o = kCommandHeaderBytes;
  for (std::size_t j = 0; j < nj; ++j, o += 8) out.torque_nm[j] = get_f64(p + o);
  for (std::size_t j = nj; j < kMaxJoints; ++j) out.torque_nm[j] = 0.0;
  return DecodeError::ok;
}

Endpoint parse_endpoint(const std::string& text) {
  const std::string expected = "expected HOST:PORT, e.g. 127.0.0.1:47001 (IPv4 address or host name, port 0-65535)";
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument(expected + ", found \"" + text + "\"");
  const std::string host = text.substr(0, colon), port = text.substr(colon + 1);
  unsigned long p = 0;
  for (char c : port) {
    if (c < '0' || c > '9' || p > 65535) throw std::invalid_argument(expected + ", found \"" + text + "\" (bad port)");
    p = p * 10 + static_cast<unsigned long>(c - '0');
  }
  if (p > 65535) throw std::invalid_argument(expected + ", found \"" + text + "\" (port beyond 65535)");
  Endpoint e;
  e.text = text;
  e.address.sin_family = AF_INET;
  e.address.sin_port = htons(static_cast<std::uint16_t>(p));
  if (inet_pton(AF_INET, host.c_str(), &e.address.sin_addr) != 1) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* res = nullptr;
    const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
    if (rc != 0 || !res)
      throw std::invalid_argument(expected + ", found \"" + text + "\" (cannot resolve host \"" + host +
                                  "\": " + gai_strerror(rc) + ")");
    e.address.sin_addr = reinterpret_cast<const sockaddr_in*>(res->ai_addr)->sin_addr;
    freeaddrinfo(res);
  }
  return e;
}

std::string to_string(const sockaddr_in& a) {
  char ip[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
  return std::string(ip) + ":" + std::to_string(ntohs(a.sin_port));
}

bool same_endpoint(const sockaddr_in& a, const sockaddr_in& b) noexcept {
  return a.sin_port == b.sin_port && a.sin_addr.s_addr == b.sin_addr.s_addr;
}

UdpSocket::UdpSocket(const Endpoint& local) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("cannot create a UDP socket: ") + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local.address), sizeof local.address) != 0) {
    const int err = errno;
    close();
    throw std::runtime_error("cannot bind UDP " + local.text + ": " + std::strerror(err) +
                             (err == EADDRINUSE ? " (another process uses the port; pick another)" : ""));
  }
}

UdpSocket::~UdpSocket() { close(); }
UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void UdpSocket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::uint16_t UdpSocket::local_port() const noexcept {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (fd_ < 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) return 0;
  return ntohs(a.sin_port);
}

long UdpSocket::receive(std::span<std::uint8_t> buffer, sockaddr_in& from) noexcept {
  if (fd_ < 0) return -1;
  socklen_t n = sizeof from;
  for (;;) {
    const ssize_t r =
        ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &n);
    if (r >= 0) return static_cast<long>(r);
    if (errno == EINTR) continue;
    // ECONNREFUSED: an ICMP "port unreachable" for an earlier send (peer not up yet).
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNREFUSED) return 0;
    return -1;
  }
}

bool UdpSocket::send(std::span<const std::uint8_t> bytes, const sockaddr_in& to) noexcept {
  if (fd_ < 0) return false;
  const ssize_t r = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&to), sizeof to);
  return r == static_cast<ssize_t>(bytes.size());
}

bool UdpSocket::wait_readable(double timeout_s) noexcept {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s <= 0.0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1e3));
  return ::poll(&p, 1, ms) > 0 && (p.revents & POLLIN);
}

}  // namespace zmpctl::wire
