#pragma once
// XBee API frames as the TDMA protocol sends them (thesis 6.2.1, Fig. 6.4):
//
//   0x7E | length (2 bytes, big-endian) | frame data (length bytes) | checksum (1 byte)
//
// with checksum = 0xFF - (sum of the frame data bytes mod 256), so that the frame data plus the
// checksum sum to 0xFF. The frame data is the API identifier followed by its data; mast's
// position packet (API identifier kPositionApiId) carries 15 bytes as the thesis's does: the
// sender's node id (1), a sequence number (2) and x, y, z in millimetres (3 x 4, signed,
// big-endian), so positions within +-2,147 km survive to the millimetre.
//
// Decoding never trusts the input: every field is checked and a bad frame is a FrameError
// naming what is wrong (not an exception: the protocol simulator counts rejects).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mast::dynamics::protocol {

inline constexpr std::uint8_t kStartDelimiter = 0x7E;
inline constexpr std::uint8_t kPositionApiId = 0x81;  // "RX/TX 16-bit address" family in XBee
inline constexpr std::size_t kPositionPayload = 15;  // bytes after the API identifier
inline constexpr std::size_t kMaxFrameData = 0xFFFF;

enum class FrameError {
  none,
  too_short,        // fewer than 5 bytes, or fewer than the length field announces
  bad_delimiter,    // first byte is not 0x7E
  empty,            // length field 0
  trailing_bytes,   // more bytes than the length field announces
  bad_checksum,
  wrong_api_id,     // a valid frame that is not a position packet
  wrong_payload,    // a position packet of the wrong size
};
std::string to_string(FrameError e);

/// 0x7E, length, data, checksum. Throws std::invalid_argument for empty data or more than
/// kMaxFrameData bytes.
std::vector<std::uint8_t> encode_frame(std::span<const std::uint8_t> frame_data);

/// The frame data of exactly one frame (bytes is the whole frame), or the error.
struct DecodedFrame {
  FrameError error = FrameError::none;
  std::vector<std::uint8_t> frame_data;
  bool ok() const { return error == FrameError::none; }
};
DecodedFrame decode_frame(std::span<const std::uint8_t> bytes);

std::uint8_t checksum(std::span<const std::uint8_t> frame_data);

struct PositionPacket {
  std::uint8_t node = 0;
  std::uint16_t sequence = 0;
  std::array<std::int32_t, 3> position_mm{};  // x, y, z

  bool operator==(const PositionPacket&) const = default;
};

/// The packet from positions in metres (rounded to the millimetre). Throws std::invalid_argument
/// for a coordinate that is not finite or does not fit in 32 bits of millimetres.
PositionPacket position_packet(std::uint8_t node, std::uint16_t sequence, double x_m, double y_m,
                               double z_m);
std::vector<std::uint8_t> encode_position(const PositionPacket& p);
struct DecodedPosition {
  FrameError error = FrameError::none;
  PositionPacket packet;
  bool ok() const { return error == FrameError::none; }
};
DecodedPosition decode_position(std::span<const std::uint8_t> bytes);

/// A receiver's byte stream: bytes arrive in any chunks; complete frames come out, and garbage
/// (noise, a frame cut short by a collision) is skipped up to the next 0x7E. Counts what it
/// rejected.
class FrameStream {
 public:
  /// Frames announcing more than max_frame_data bytes are treated as garbage at once instead
  /// of stalling the receiver until that many bytes arrived (a damaged length field).
  explicit FrameStream(std::size_t max_frame_data = 256) : max_frame_data_(max_frame_data) {}
  void push(std::span<const std::uint8_t> bytes);
  /// The next complete, valid frame's data, if any.
  std::optional<std::vector<std::uint8_t>> next();
  long rejected_frames() const { return rejected_frames_; }  // a delimiter and length, bad checksum
  long skipped_bytes() const { return skipped_bytes_; }

 private:
  std::size_t max_frame_data_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;
  long rejected_frames_ = 0, skipped_bytes_ = 0;
};

}  // namespace mast::dynamics::protocol
