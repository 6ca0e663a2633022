// libFuzzer target for the robot wire protocol decoders (core/src/robot_protocol.cpp): any byte
// string must decode or be rejected with a reason, never crash, read out of bounds or hit
// undefined behaviour; whatever decodes must re-encode to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "zmpctl/robot/protocol.hpp"

using namespace zmpctl::wire;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  std::uint8_t out[kMaxDatagramBytes];

  SensorMessage s;
  const DecodeError es = decode(in, s);
  if (static_cast<std::uint8_t>(es) >= static_cast<std::uint8_t>(DecodeError::kCount)) std::abort();
  if (es == DecodeError::ok) {
    if (s.joints > zmpctl::kMaxJoints || s.cells > zmpctl::kMaxCells) std::abort();
    const std::size_t n = encode(s, out);
    if (n != size || std::memcmp(out, data, size) != 0) std::abort();  // a decoded frame round-trips exactly
  }

  CommandMessage c;
  const DecodeError ec = decode(in, c);
  if (static_cast<std::uint8_t>(ec) >= static_cast<std::uint8_t>(DecodeError::kCount)) std::abort();
  if (ec == DecodeError::ok) {
    if (c.joints > zmpctl::kMaxJoints || static_cast<std::uint8_t>(c.mode) > 2) std::abort();
    const std::size_t n = encode(c, out);
    if (n != size || std::memcmp(out, data, size) != 0) std::abort();
  }
  // A datagram is never both kinds.
  if (es == DecodeError::ok && ec == DecodeError::ok) std::abort();
  return 0;
}
