// libFuzzer harness for the XBee frame decoder: any input must decode or be
// rejected without a crash or a sanitizer report; an accepted frame must re-encode to the same
// bytes; the receiver's stream must consume any byte sequence. Built and run by scripts/fuzz.sh.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "mast/dynamics/protocol/xbee_frame.hpp"

namespace mp = mast::dynamics::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const auto f = mp::decode_frame(bytes);
  if (f.ok() && mp::encode_frame(f.frame_data) != std::vector<std::uint8_t>(bytes.begin(), bytes.end()))
    std::abort();  // accepted, but not what the encoder makes of it
  const auto p = mp::decode_position(bytes);
  if (p.ok() && mp::encode_position(p.packet) != std::vector<std::uint8_t>(bytes.begin(), bytes.end()))
    std::abort();
  mp::FrameStream stream(64);
  const std::size_t half = size / 2;
  stream.push(bytes.first(half));
  while (stream.next()) {
  }
  stream.push(bytes.subspan(half));
  while (auto frame = stream.next())
    if (frame->empty()) std::abort();
  return 0;
}
