// Framing: the byte layout, the CRC, and every way a frame can be wrong.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "arcsym/firmware/protocol.hpp"

namespace arcsym::firmware::protocol {
namespace {

std::vector<std::uint8_t> bytes(std::initializer_list<int> v) {
  std::vector<std::uint8_t> out;
  for (int b : v) out.push_back(static_cast<std::uint8_t>(b));
  return out;
}

void append_crc(std::vector<std::uint8_t>& f) {
  const std::uint32_t c = crc32(f.data(), f.size());
  for (int i = 0; i < 4; ++i) f.push_back(static_cast<std::uint8_t>(c >> (8 * i)));
}

/// START, sequence 0x01020304, payload = token 0x0A0B0C0D, written out byte by byte.
std::vector<std::uint8_t> hand_built_start() {
  auto f = bytes(
      {'A', 'W', 'L', 'D', 2, 0x06, 0x04, 0x03, 0x02, 0x01, 0x04, 0x00, 0x0D, 0x0C, 0x0B, 0x0A});
  append_crc(f);
  return f;
}

TEST(ProtocolFrame, Crc32IsTheIeeeCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926U);
  // Chaining two halves gives the same as one pass.
  const auto* b = reinterpret_cast<const std::uint8_t*>(s);
  EXPECT_EQ(crc32(b + 4, 5, crc32(b, 4)), 0xCBF43926U);
}

TEST(ProtocolFrame, EncodeWritesTheDocumentedLayout) {
  const std::uint8_t token[4] = {0x0D, 0x0C, 0x0B, 0x0A};
  std::uint8_t out[kMaxFrame];
  const std::size_t n = encode_frame(MsgType::start, 0x01020304U, token, 4, out, sizeof out);
  const auto expect = hand_built_start();
  ASSERT_EQ(n, expect.size());
  EXPECT_EQ(std::memcmp(out, expect.data(), n), 0);
}

TEST(ProtocolFrame, DecodeAHandBuiltFrame) {
  const auto f = hand_built_start();
  const Decoded d = decode_frame(f.data(), f.size());
  ASSERT_EQ(d.status, DecodeStatus::ok);
  EXPECT_EQ(d.header.type, MsgType::start);
  EXPECT_EQ(d.header.sequence, 0x01020304U);
  EXPECT_EQ(d.header.length, 4);
  EXPECT_EQ(d.consumed, f.size());
  EXPECT_EQ(d.payload, f.data() + kHeaderSize);
}

TEST(ProtocolFrame, EveryTruncationNeedsMoreAndConsumesNothing) {
  const auto f = hand_built_start();
  for (std::size_t n = 0; n < f.size(); ++n) {
    const Decoded d = decode_frame(f.data(), n);
    EXPECT_EQ(d.status, DecodeStatus::need_more) << n;
    EXPECT_EQ(d.consumed, 0u) << n;
  }
}

TEST(ProtocolFrame, AnyFlippedBitInHeaderOrPayloadIsCaught) {
  const auto good = hand_built_start();
  for (std::size_t byte = 0; byte < good.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto f = good;
      f[byte] ^= static_cast<std::uint8_t>(1U << bit);
      const Decoded d = decode_frame(f.data(), f.size());
      EXPECT_NE(d.status, DecodeStatus::ok) << byte << ":" << bit;
    }
  }
}

TEST(ProtocolFrame, BadCrcSkipsExactlyTheFrame) {
  auto f = hand_built_start();
  f[13] ^= 0x40;  // payload
  const auto next = hand_built_start();
  f.insert(f.end(), next.begin(), next.end());
  const Decoded d = decode_frame(f.data(), f.size());
  EXPECT_EQ(d.status, DecodeStatus::bad_crc);
  EXPECT_EQ(d.consumed, next.size());
  EXPECT_EQ(decode_frame(f.data() + d.consumed, f.size() - d.consumed).status, DecodeStatus::ok);
}

TEST(ProtocolFrame, GarbageBeforeAFrameIsSkippedToTheMagic) {
  auto f = bytes({'x', 'A', 'W', 'x', 'A'});
  const auto good = hand_built_start();
  f.insert(f.end(), good.begin(), good.end());
  std::size_t off = 0;
  int errors = 0;
  Decoded d;
  while ((d = decode_frame(f.data() + off, f.size() - off)).status == DecodeStatus::bad_magic) {
    ASSERT_GT(d.consumed, 0u);
    off += d.consumed;
    ++errors;
  }
  EXPECT_EQ(d.status, DecodeStatus::ok);
  EXPECT_EQ(off, 5u);
  EXPECT_LE(errors, 3);
}

TEST(ProtocolFrame, LengthBeyondTheLimitIsRefusedWithoutWaitingForIt) {
  auto f = bytes({'A', 'W', 'L', 'D', 2, 0x03, 0, 0, 0, 0, 0x01, 0x10});  // 4097 bytes
  const Decoded d = decode_frame(f.data(), f.size());
  EXPECT_EQ(d.status, DecodeStatus::bad_length);
  EXPECT_EQ(d.consumed, f.size());  // no other magic in it
  std::uint8_t out[kMaxFrame + 8];
  std::uint8_t big[kMaxPayload + 1] = {};
  EXPECT_EQ(encode_frame(MsgType::path_samples, 0, big, kMaxPayload + 1, out, sizeof out), 0u);
  EXPECT_EQ(encode_frame(MsgType::path_samples, 0, big, kMaxPayload, out, sizeof out), kMaxFrame);
  EXPECT_EQ(encode_frame(MsgType::path_samples, 0, big, kMaxPayload, out, kMaxFrame - 1), 0u);
}

TEST(ProtocolFrame, OtherVersionAndUnknownTypeAreNamedAndSkipped) {
  auto v1 = bytes({'A', 'W', 'L', 'D', 1, 0x08, 1, 0, 0, 0, 0, 0});  // the version before this
  append_crc(v1);
  Decoded d = decode_frame(v1.data(), v1.size());
  EXPECT_EQ(d.status, DecodeStatus::bad_version);
  EXPECT_EQ(d.header.version, 1);
  EXPECT_EQ(d.consumed, v1.size());
  auto unknown = bytes({'A', 'W', 'L', 'D', 2, 0x42, 1, 0, 0, 0, 0, 0});
  append_crc(unknown);
  d = decode_frame(unknown.data(), unknown.size());
  EXPECT_EQ(d.status, DecodeStatus::unknown_type);
  EXPECT_EQ(d.consumed, unknown.size());
}

}  // namespace
}  // namespace arcsym::firmware::protocol
