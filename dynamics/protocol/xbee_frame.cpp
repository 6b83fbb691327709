#include "mast/dynamics/protocol/xbee_frame.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mast::dynamics::protocol {

std::string to_string(FrameError e) {
  switch (e) {
    case FrameError::none: return "ok";
    case FrameError::too_short: return "frame shorter than its length field announces";
    case FrameError::bad_delimiter: return "first byte is not the start delimiter 0x7E";
    case FrameError::empty: return "length field is 0";
    case FrameError::trailing_bytes: return "bytes after the checksum";
    case FrameError::bad_checksum: return "checksum does not match the frame data";
    case FrameError::wrong_api_id: return "not a position packet (API identifier)";
    case FrameError::wrong_payload: return "position packet of the wrong size";
  }
  return "unknown";
}

std::uint8_t checksum(std::span<const std::uint8_t> data) {
  unsigned sum = 0;
  for (std::uint8_t b : data) sum += b;
  return static_cast<std::uint8_t>(0xFF - (sum & 0xFF));
}

std::vector<std::uint8_t> encode_frame(std::span<const std::uint8_t> data) {
  if (data.empty() || data.size() > kMaxFrameData)
    throw std::invalid_argument("XBee frame data of " + std::to_string(data.size()) +
                                " bytes: must be 1 to 65535");
  std::vector<std::uint8_t> out;
  out.reserve(data.size() + 4);
  out.push_back(kStartDelimiter);
  out.push_back(static_cast<std::uint8_t>(data.size() >> 8));
  out.push_back(static_cast<std::uint8_t>(data.size() & 0xFF));
  out.insert(out.end(), data.begin(), data.end());
  out.push_back(checksum(data));
  return out;
}

DecodedFrame decode_frame(std::span<const std::uint8_t> bytes) {
  DecodedFrame d;
  if (bytes.size() < 5) return {FrameError::too_short, {}};
  if (bytes[0] != kStartDelimiter) return {FrameError::bad_delimiter, {}};
  const std::size_t length = (static_cast<std::size_t>(bytes[1]) << 8) | bytes[2];
  if (length == 0) return {FrameError::empty, {}};
  if (bytes.size() < length + 4) return {FrameError::too_short, {}};
  if (bytes.size() > length + 4) return {FrameError::trailing_bytes, {}};
  const auto data = bytes.subspan(3, length);
  if (checksum(data) != bytes[3 + length]) return {FrameError::bad_checksum, {}};
  d.frame_data.assign(data.begin(), data.end());
  return d;
}

PositionPacket position_packet(std::uint8_t node, std::uint16_t sequence, double x, double y, double z) {
  PositionPacket p;
  p.node = node;
  p.sequence = sequence;
  const double v[3] = {x, y, z};
  for (int i = 0; i < 3; ++i) {
    const double mm = std::round(v[i] * 1000.0);
    if (!std::isfinite(mm) || mm < std::numeric_limits<std::int32_t>::min() ||
        mm > std::numeric_limits<std::int32_t>::max())
      throw std::invalid_argument("position packet of node " + std::to_string(node) + ": coordinate " +
                                  std::to_string(i) + " = " + std::to_string(v[i]) +
                                  " m does not fit in 32 bits of millimetres (|x| < 2147483 m)");
    p.position_mm[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(mm);
  }
  return p;
}

std::vector<std::uint8_t> encode_position(const PositionPacket& p) {
  std::vector<std::uint8_t> data;
  data.reserve(1 + kPositionPayload);
  data.push_back(kPositionApiId);
  data.push_back(p.node);
  data.push_back(static_cast<std::uint8_t>(p.sequence >> 8));
  data.push_back(static_cast<std::uint8_t>(p.sequence & 0xFF));
  for (std::int32_t c : p.position_mm) {
    const auto u = static_cast<std::uint32_t>(c);
    for (int s = 24; s >= 0; s -= 8) data.push_back(static_cast<std::uint8_t>((u >> s) & 0xFF));
  }
  return encode_frame(data);
}

DecodedPosition decode_position(std::span<const std::uint8_t> bytes) {
  const DecodedFrame f = decode_frame(bytes);
  if (!f.ok()) return {f.error, {}};
  if (f.frame_data[0] != kPositionApiId) return {FrameError::wrong_api_id, {}};
  if (f.frame_data.size() != 1 + kPositionPayload) return {FrameError::wrong_payload, {}};
  DecodedPosition d;
  const auto& b = f.frame_data;
  d.packet.node = b[1];
  d.packet.sequence = static_cast<std::uint16_t>((b[2] << 8) | b[3]);
  for (std::size_t i = 0; i < 3; ++i) {
    std::uint32_t u = 0;
    for (std::size_t k = 0; k < 4; ++k) u = (u << 8) | b[4 + 4 * i + k];
    d.packet.position_mm[i] = static_cast<std::int32_t>(u);
  }
  return d;
}

void FrameStream::push(std::span<const std::uint8_t> bytes) {
  if (start_ > 4096 && start_ * 2 > buffer_.size()) {  // drop consumed bytes now and then
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<std::vector<std::uint8_t>> FrameStream::next() {
  while (start_ < buffer_.size()) {
    if (buffer_[start_] != kStartDelimiter) {
      ++start_, ++skipped_bytes_;
      continue;
    }
    if (buffer_.size() - start_ < 3) return std::nullopt;  // length not here yet
    const std::size_t length = (static_cast<std::size_t>(buffer_[start_ + 1]) << 8) | buffer_[start_ + 2];
    if (length == 0 || length > max_frame_data_) {
      ++start_, ++skipped_bytes_;
      continue;
    }
    if (buffer_.size() - start_ < length + 4) return std::nullopt;  // wait for the rest
    const std::span<const std::uint8_t> frame(buffer_.data() + start_, length + 4);
    const DecodedFrame d = decode_frame(frame);
    if (d.ok()) {
      start_ += length + 4;
      return d.frame_data;
    }
    // A delimiter inside garbage or a damaged frame: resynchronise on the next byte.
    ++rejected_frames_;
    ++start_, ++skipped_bytes_;
  }
  return std::nullopt;
}

}  // namespace mast::dynamics::protocol
