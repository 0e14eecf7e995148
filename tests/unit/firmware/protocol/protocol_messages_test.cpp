// Message payloads: round trips, sizes, and the refusal of short, long or out-of-range ones.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "arcsym/firmware/protocol_messages.hpp"

namespace arcsym::firmware::protocol {
namespace {

TEST(ProtocolMessages, PathSamplesRoundTripAtTheBatchLimit) {
  PathSamples m;
  m.first = 123456;
  m.count = kMaxSamplesPerBatch;
  for (std::size_t k = 0; k < kMaxSamplesPerBatch; ++k)
    m.samples[k] = {{0.1 * k, -0.2, 1e-300}, {0.0, 0.0, -1.0 - k}};
  std::uint8_t buf[kMaxPayload];
  const std::size_t n = encode(m, buf, sizeof buf);
  ASSERT_EQ(n, 6u + 48u * kMaxSamplesPerBatch);
  ASSERT_LE(n, kMaxPayload);
  PathSamples back;
  ASSERT_TRUE(decode(buf, n, back));
  EXPECT_EQ(back.first, m.first);
  EXPECT_EQ(back.count, m.count);
  for (std::size_t k = 0; k < kMaxSamplesPerBatch; ++k) {
    EXPECT_EQ(back.samples[k].p, m.samples[k].p);
    EXPECT_EQ(back.samples[k].q, m.samples[k].q);
  }
  // One byte short, one too many, and a count that disagrees with the size.
  EXPECT_FALSE(decode(buf, n - 1, back));
  buf[n] = 0;
  EXPECT_FALSE(decode(buf, n + 1, back));
  buf[4] = 3;  // count 3 with 80 samples' bytes
  buf[5] = 0;
  EXPECT_FALSE(decode(buf, n, back));
}

TEST(ProtocolMessages, CountBeyondTheBatchLimitIsRefused) {
  std::uint8_t buf[6] = {0, 0, 0, 0, static_cast<std::uint8_t>(kMaxSamplesPerBatch + 1), 0};
  PathSamples m;
  EXPECT_FALSE(decode(buf, sizeof buf, m));
  m.count = kMaxSamplesPerBatch + 1;
  std::uint8_t out[kMaxPayload];
  EXPECT_EQ(encode(m, out, sizeof out), 0u);
}

TEST(ProtocolMessages, HandBuiltAckDecodes) {
  const std::uint8_t p[12] = {7, 0, 0, 0, 0x00, 0x10, 0, 0, 0x2C, 0x01, 0, 0};
  Ack a;
  ASSERT_TRUE(decode(p, sizeof p, a));
  EXPECT_EQ(a.sequence, 7u);
  EXPECT_EQ(a.credit, 4096u);
  EXPECT_EQ(a.validated, 300u);
}

TEST(ProtocolMessages, ErrorTextIsBoundedAndRoundTrips) {
  const std::string long_text(300, 'x');
  const Error e = make_error(9, ErrorCode::path_rejected, 42, "%s", long_text.c_str());
  EXPECT_EQ(e.length, kMaxErrorText);
  std::uint8_t buf[kMaxPayload];
  const std::size_t n = encode(e, buf, sizeof buf);
  ASSERT_EQ(n, 11u + kMaxErrorText);
  Error back;
  ASSERT_TRUE(decode(buf, n, back));
  EXPECT_EQ(back.code, ErrorCode::path_rejected);
  EXPECT_EQ(back.sample, 42u);
  EXPECT_EQ(std::strlen(back.text.data()), kMaxErrorText);
  buf[10] = 250;  // a length beyond the limit
  EXPECT_FALSE(decode(buf, n, back));
}

TEST(ProtocolMessages, StatusRoundTripsAndRefusesUnknownStates) {
  StatusMessage m;
  m.status.state = ControllerState::running;
  m.status.last_stop = StopReason::drive_fault;
  m.status.fault_node = 3;
  m.status.fault_code = 0x8130;
  m.status.path_index = 1234;
  m.status.theta = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  m.status.margin[5] = -0.25;
  m.status.stats.overruns = 5;
  m.status.stats.latency_max_ns = 77000;
  m.status.heap_allocations = 0;
  m.intake = IntakeState::streaming;
  m.credit = 99;
  m.token = 0xDEADBEEF;
  m.status.arc_state = 3;  // welding
  m.status.arc_current_a = 190.0;
  m.status.arcs_established = 2;
  m.status.arc_hold_cycles = 150;
  std::uint8_t buf[kMaxPayload];
  const std::size_t n = encode(m, buf, sizeof buf);
  ASSERT_EQ(n, 283u);  // the layout documented in protocol_messages.hpp
  StatusMessage back;
  ASSERT_TRUE(decode(buf, n, back));
  EXPECT_EQ(back.status.state, ControllerState::running);
  EXPECT_EQ(back.status.last_stop, StopReason::drive_fault);
  EXPECT_EQ(back.status.fault_code, 0x8130);
  EXPECT_EQ(back.status.theta, m.status.theta);
  EXPECT_EQ(back.status.margin[5], -0.25);
  EXPECT_EQ(back.status.stats.latency_max_ns, 77000u);
  EXPECT_EQ(back.intake, IntakeState::streaming);
  EXPECT_EQ(back.token, 0xDEADBEEF);
  EXPECT_EQ(back.status.arc_state, 3);
  EXPECT_EQ(back.status.arc_current_a, 190.0);
  EXPECT_EQ(back.status.arcs_established, 2u);
  EXPECT_EQ(back.status.arc_hold_cycles, 150u);
  // An arc state this build does not know is another build's peer: refused.
  buf[266] = 6;
  EXPECT_FALSE(decode(buf, n, back));
  buf[0] = 42;  // no such state
  EXPECT_FALSE(decode(buf, n, back));
}

TEST(ProtocolMessages, HelloAckRoundTripsAndNeedsACycle) {
  HelloAck a;
  a.cycle_s = 0.004;
  a.ring_capacity = 4096;
  a.joint_max[2] = 3.9;
  a.placement_R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::uint8_t buf[kMaxPayload];
  const std::size_t n = encode(a, buf, sizeof buf);
  HelloAck back;
  ASSERT_TRUE(decode(buf, n, back));
  EXPECT_EQ(back.cycle_s, 0.004);
  EXPECT_EQ(back.joint_max[2], 3.9);
  EXPECT_EQ(back.placement_R, a.placement_R);
  a.cycle_s = 0.0;
  EXPECT_FALSE(decode(buf, encode(a, buf, sizeof buf), back));
}

TEST(ProtocolMessages, HelloAckCarriesTheCellsNameAndDigest) {
  HelloAck a;
  a.cycle_s = 0.004;
  std::snprintf(a.cell_name.data(), a.cell_name.size(), "ur5e-torch");
  for (std::size_t i = 0; i < a.cell_digest.size(); ++i)
    a.cell_digest[i] = static_cast<std::uint8_t>(7 * i + 1);
  std::uint8_t buf[kMaxPayload];
  const std::size_t n = encode(a, buf, sizeof buf);
  HelloAck back;
  ASSERT_TRUE(decode(buf, n, back));
  EXPECT_STREQ(back.cell_name.data(), "ur5e-torch");
  EXPECT_EQ(back.cell_digest, a.cell_digest);
  // A name that fills the field is cut, never read past its end.
  a.cell_name.fill('x');
  ASSERT_TRUE(decode(buf, encode(a, buf, sizeof buf), back));
  EXPECT_EQ(std::strlen(back.cell_name.data()), a.cell_name.size() - 1);
  EXPECT_FALSE(decode(buf, n - 1, back));
}

TEST(ProtocolMessages, CellTextPartsRoundTripAndMustFitTheirWhole) {
  CellText m;
  m.total = 3000;
  m.offset = 2048;
  m.count = 952;
  for (std::size_t i = 0; i < m.count; ++i) m.bytes[i] = static_cast<char>('a' + i % 26);
  std::uint8_t buf[kMaxPayload];
  const std::size_t n = encode(m, buf, sizeof buf);
  ASSERT_EQ(n, 10u + 952u);
  CellText back;
  ASSERT_TRUE(decode(buf, n, back));
  EXPECT_EQ(back.total, 3000u);
  EXPECT_EQ(back.offset, 2048u);
  EXPECT_EQ(back.count, 952);
  EXPECT_EQ(std::memcmp(back.bytes.data(), m.bytes.data(), m.count), 0);
  EXPECT_FALSE(decode(buf, n - 1, back));  // fewer bytes than count says
  m.total = 2999;                          // a part reaching past the whole
  EXPECT_FALSE(decode(buf, encode(m, buf, sizeof buf), back));
  m.total = 5000;
  m.count = static_cast<std::uint16_t>(kMaxCellChunk + 1);
  EXPECT_EQ(encode(m, buf, sizeof buf), 0u);
}

TEST(ProtocolMessages, FixedSizeMessagesRefuseOtherSizes) {
  std::uint8_t buf[64] = {};
  PathBegin b;
  EXPECT_TRUE(decode(buf, 12, b));
  EXPECT_FALSE(decode(buf, 11, b));
  EXPECT_FALSE(decode(buf, 13, b));
  PathPipeBride pb;
  std::uint8_t out[64];
  const std::size_t n = encode(pb, out, sizeof out);
  EXPECT_EQ(n, 60u);
  EXPECT_TRUE(decode(out, n, pb));
  EXPECT_FALSE(decode(out, n - 1, pb));
  Token t;
  EXPECT_FALSE(decode(buf, 0, t));
  Hello h;
  EXPECT_TRUE(decode(buf, 17, h));
  EXPECT_FALSE(decode(buf, 16, h));
}

}  // namespace
}  // namespace arcsym::firmware::protocol
