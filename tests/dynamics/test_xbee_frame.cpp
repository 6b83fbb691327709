// XBee API frames (thesis Fig. 6.4): round trips, the checksum against a frame
// computed by hand, every single-byte corruption rejected, random corruptions and random bytes
// never crash the decoder or the stream (seeded fuzzing; MAST_FUZZ_CASES cases), and the stream
// recovers frames from garbage.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "mast/dynamics/protocol/xbee_frame.hpp"
#include "tests/support/property_cases.hpp"

namespace {

namespace mp = mast::dynamics::protocol;

TEST(XbeeFrame, ChecksumOfAFrameComputedByHand) {
  // Frame data 0x01 0x02 0x03: sum 6, checksum 0xFF - 6 = 0xF9, length 3.
  const std::vector<std::uint8_t> data = {0x01, 0x02, 0x03};
  EXPECT_EQ(mp::encode_frame(data), (std::vector<std::uint8_t>{0x7E, 0x00, 0x03, 0x01, 0x02, 0x03, 0xF9}));
  // The sum of frame data and checksum is 0xFF for any data.
  const std::vector<std::uint8_t> big(300, 0xAB);
  const auto f = mp::encode_frame(big);
  unsigned sum = 0;
  for (std::size_t i = 3; i < f.size(); ++i) sum += f[i];
  EXPECT_EQ(sum & 0xFF, 0xFFu);
  EXPECT_EQ(f[1], 0x01);
  EXPECT_EQ(f[2], 0x2C);  // 300 = 0x012C
}

TEST(XbeeFrame, PositionPacketRoundTripsToTheMillimetre) {
  const auto p = mp::position_packet(3, 65535, -1234.5674, 0.0006, 2147483.0);
  const auto bytes = mp::encode_position(p);
  EXPECT_EQ(bytes.size(), 1 + 2 + 1 + mp::kPositionPayload + 1);  // 15-byte payload as the thesis's
  const auto d = mp::decode_position(bytes);
  ASSERT_TRUE(d.ok()) << mp::to_string(d.error);
  EXPECT_EQ(d.packet, p);
  EXPECT_EQ(d.packet.position_mm[0], -1234567);
  EXPECT_EQ(d.packet.position_mm[1], 1);
  EXPECT_THROW(mp::position_packet(1, 0, 3e6, 0, 0), std::invalid_argument);
  EXPECT_THROW(mp::position_packet(1, 0, std::nan(""), 0, 0), std::invalid_argument);
}

TEST(XbeeFrame, DecoderNamesEveryKindOfBadFrame) {
  const auto good = mp::encode_position(mp::position_packet(1, 7, 1, 2, 3));
  auto bad = good;
  bad[0] = 0x7D;
  EXPECT_EQ(mp::decode_frame(bad).error, mp::FrameError::bad_delimiter);
  EXPECT_EQ(mp::decode_frame(std::span(good).first(good.size() - 1)).error, mp::FrameError::too_short);
  auto longer = good;
  longer.push_back(0);
  EXPECT_EQ(mp::decode_frame(longer).error, mp::FrameError::trailing_bytes);
  EXPECT_EQ(mp::decode_frame(std::vector<std::uint8_t>{0x7E, 0, 0, 0xFF, 0}).error, mp::FrameError::empty);
  EXPECT_EQ(mp::decode_position(mp::encode_frame(std::vector<std::uint8_t>{0x10, 1, 2})).error,
            mp::FrameError::wrong_api_id);
  EXPECT_EQ(mp::decode_position(mp::encode_frame(std::vector<std::uint8_t>{mp::kPositionApiId, 1, 2})).error,
            mp::FrameError::wrong_payload);
}

TEST(XbeeFrame, EverySingleByteCorruptionOfThePayloadOrChecksumIsRejected) {
  const auto good = mp::encode_position(mp::position_packet(2, 300, 10.5, -20.25, 1.5));
  int rejected = 0, tried = 0;
  for (std::size_t i = 3; i < good.size(); ++i)
    for (int flip = 1; flip < 256; ++flip) {
      auto bad = good;
      bad[i] = static_cast<std::uint8_t>(bad[i] ^ flip);
      ++tried;
      if (mp::decode_frame(bad).error == mp::FrameError::bad_checksum) ++rejected;
    }
  EXPECT_EQ(rejected, tried);  // a one-byte change always moves the sum mod 256
}

TEST(XbeeFrame, FuzzedFramesNeverCrashAndCorruptionsAreRejectedAtTheChecksumRate) {
  const int cases = mast::testing::property_cases("MAST_FUZZ_CASES", 20000);
  std::mt19937_64 rng(6);
  std::uniform_int_distribution<int> byte(0, 255), count(2, 6);
  const auto good = mp::encode_position(mp::position_packet(4, 9, 1, 2, 3));
  int accepted_changed = 0, changed = 0;
  for (int c = 0; c < cases; ++c) {
    // Random bytes of random length: the decoder must return, never read out of bounds.
    std::vector<std::uint8_t> junk(static_cast<std::size_t>(byte(rng) % 40));
    for (auto& b : junk) b = static_cast<std::uint8_t>(byte(rng));
    if (!junk.empty() && c % 2 == 0) junk[0] = mp::kStartDelimiter;
    (void)mp::decode_position(junk);
    // Several corrupted bytes inside the frame data: accepted only when the sum mod 256 and
    // the structure survive, about 1 in 256.
    auto bad = good;
    const int n = count(rng);
    for (int k = 0; k < n; ++k) {
      const auto at = 3 + static_cast<std::size_t>(byte(rng)) % (bad.size() - 4);
      bad[at] = static_cast<std::uint8_t>(byte(rng));
    }
    if (bad == good) continue;
    ++changed;
    if (mp::decode_frame(bad).ok()) ++accepted_changed;
  }
  // Binomial(changed, 1/256): the bound is 6 sigma above its mean.
  const double mean = changed / 256.0;
  EXPECT_LT(accepted_changed, mean + 6 * std::sqrt(mean) + 1) << changed << " corrupted frames";
}

TEST(XbeeFrame, StreamRecoversFramesFromGarbageAndChunks) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> wire;
  std::vector<mp::PositionPacket> sent;
  for (int k = 0; k < 50; ++k) {
    for (int g = byte(rng) % 8; g > 0; --g) wire.push_back(static_cast<std::uint8_t>(byte(rng)));
    if (k % 7 == 3) {  // a frame cut short by a collision
      const auto f = mp::encode_position(mp::position_packet(9, 0, 5, 5, 5));
      wire.insert(wire.end(), f.begin(), f.begin() + 6);
    }
    sent.push_back(mp::position_packet(static_cast<std::uint8_t>(k % 6), static_cast<std::uint16_t>(k), k, -k, 0.5));
    const auto f = mp::encode_position(sent.back());
    wire.insert(wire.end(), f.begin(), f.end());
  }
  mp::FrameStream stream;
  std::vector<mp::PositionPacket> got;
  for (std::size_t at = 0; at < wire.size();) {  // chunks of 1-16 bytes
    const std::size_t n = std::min<std::size_t>(wire.size() - at, 1 + static_cast<std::size_t>(byte(rng) % 16));
    stream.push(std::span(wire).subspan(at, n));
    at += n;
    while (auto data = stream.next()) {
      const auto d = mp::decode_position(mp::encode_frame(*data));
      if (d.ok()) got.push_back(d.packet);
    }
  }
  // Every sent frame comes out (garbage may by chance hide none of them: the seed is fixed and
  // checked here), in order.
  EXPECT_EQ(got, sent);
  EXPECT_GT(stream.skipped_bytes(), 0);
}

}  // namespace
