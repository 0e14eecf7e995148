// The intake server on 127.0.0.1 (ephemeral port) against a fake cycle: a whole weld, a STOP,
// and each kind of bad input answered with ERROR while the server keeps serving.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <thread>

#include "arcsym/kinematics/pipe_bride.hpp"
#include "fake_cycle.hpp"
#include "intake_on_loopback.hpp"

namespace arcsym::firmware {
namespace {

using namespace protocol;
using testing::FakeCycle;
using testing::Frame;
using testing::kDt;
using testing::TestClient;

class IntakeServerTest : public testing::IntakeOnLoopback {
 protected:
  /// Without avoidance the pipe-bride's whole turn stays inside the limits at the default
  /// placement (mid leaves them late in the turn: docs/reproduction.md). The five-DOF tests
  /// run with mid, weldctl's default, on paths short enough to stay inside.
  virtual Strategy strategy() const { return Strategy::none; }

  void configure(WeldctlConfig& c) override { c.controller.strategy = strategy(); }
  void before_listen() override {
    cycle = std::make_unique<FakeCycle>(ring, mailbox, board, config.cell.home);
  }

  /// Past HELLO, whose answer names the cycle and the ring's capacity.
  std::unique_ptr<TestClient> hello() {
    HelloAck a;
    auto c = IntakeOnLoopback::hello(nullptr, &a);
    EXPECT_EQ(a.cycle_s, kDt);
    EXPECT_EQ(a.ring_capacity, WeldPathRing::capacity());
    return c;
  }

  /// The next ERROR's text. No ERROR in time (a timeout, or another frame) is a failure: a
  /// server that answers nothing must not pass.
  static std::string error_text(TestClient& c, ErrorCode expect_code, int timeout_ms = 5000) {
    Error e;
    if (!c.expect(MsgType::error, e, timeout_ms)) {
      ADD_FAILURE() << "expected ERROR " << static_cast<int>(expect_code)
                    << ", got no ERROR within " << timeout_ms << " ms (last frame type "
                    << static_cast<int>(c.last().type) << ")";
      return "(no ERROR)";
    }
    EXPECT_EQ(e.code, expect_code) << e.text.data();
    return e.text.data();
  }

  /// Waits for RUN_END and returns it.
  static StatusMessage run_end(TestClient& c) {
    StatusMessage m;
    Frame f;
    while (c.receive(f, 20000))
      if (f.type == MsgType::run_end) {
        EXPECT_TRUE(decode(f.payload.data(), f.payload.size(), m));
        return m;
      }
    ADD_FAILURE() << "no RUN_END";
    return m;
  }

  /// Sends n five-DOF pipe-bride samples (a slow turn), with `edit` applied to each.
  template <class Edit>
  static void send_samples(TestClient& c, int n, Edit edit) {
    PathSamples b;
    int k = 0;
    while (k < n) {
      b.first = static_cast<std::uint32_t>(k);
      b.count = 0;
      for (; k < n && b.count < kMaxSamplesPerBatch; ++k, ++b.count) {
        const PathSample s = pipe_bride_sample(PipeBride{}, k * kDt);
        WireSample w;
        for (int r = 0; r < 3; ++r) {
          w.p[static_cast<std::size_t>(r)] = s.pose.p(r);
          w.q[static_cast<std::size_t>(r)] = s.pose.R(r, 2);
        }
        edit(k, w);
        b.samples[b.count] = w;
      }
      c.send(MsgType::path_samples, b);
    }
  }

  std::unique_ptr<FakeCycle> cycle;
};

class FiveDofIntakeTest : public IntakeServerTest {
 protected:
  Strategy strategy() const override { return Strategy::mid; }
};

TEST_F(IntakeServerTest, PipeBrideLongerThanTheRingStreamsToTheEnd) {
  auto c = hello();
  PathPipeBride pb;  // 280 s at 40 ms: 7000 samples, more than the ring holds
  c->send(MsgType::path_pipe_bride, pb);
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a)) << static_cast<int>(c->last().type);
  EXPECT_EQ(a.validated, WeldPathRing::capacity() + 1);  // the ring's worth plus one held back
  EXPECT_EQ(ring.size(), WeldPathRing::capacity());
  EXPECT_EQ(cycle->starts.load(), 0u);  // nothing moves before START
  c->send(MsgType::start, Token{7});
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  const StatusMessage end = run_end(*c);
  EXPECT_EQ(end.status.last_stop, StopReason::path_complete);
  EXPECT_EQ(end.status.path_index, 7000u);
  EXPECT_EQ(end.status.path_length, 7000u);
  EXPECT_EQ(end.token, 7u);
  EXPECT_EQ(cycle->executed.load(), 7000u);
}

TEST_F(FiveDofIntakeTest, SampledPathIsValidatedWholeThenRunsAndReportsStatus) {
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{300, kDt});
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  EXPECT_EQ(a.credit, 300u);
  send_samples(*c, 300, [](int, WireSample&) {});
  for (int b = 0; b < 4; ++b) ASSERT_TRUE(c->expect(MsgType::ack, a));
  c->send_u32(MsgType::path_end, 300);
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  EXPECT_EQ(a.validated, 300u);
  c->send_payload(MsgType::status_req, nullptr, 0);
  StatusMessage s;
  ASSERT_TRUE(c->expect(MsgType::status, s));
  EXPECT_EQ(s.intake, IntakeState::validated);
  EXPECT_EQ(s.status.state, ControllerState::idle);
  EXPECT_EQ(ring.size(), 300u);
  c->send(MsgType::start, Token{1});
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  const StatusMessage end = run_end(*c);
  EXPECT_EQ(end.status.last_stop, StopReason::path_complete);
  EXPECT_EQ(end.status.path_index, 300u);
}

TEST_F(IntakeServerTest, RampedPipeBrideRunFitsTheRingAndIsValidatedWhole) {
  auto c = hello();
  PathPipeBride pb;
  pb.period_s = 28.0;  // time-scaled: 700 cycles of 40 ms a turn
  pb.ramp_s = 1.0;     // + 25 cycles of ramps: 725 samples, from rest to rest
  c->send(MsgType::path_pipe_bride, pb);
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a)) << static_cast<int>(c->last().type);
  EXPECT_EQ(a.validated, 725u);
  c->send_payload(MsgType::status_req, nullptr, 0);
  StatusMessage s;
  ASSERT_TRUE(c->expect(MsgType::status, s));
  EXPECT_EQ(s.intake, IntakeState::validated);
  c->send(MsgType::start, Token{5});
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  const StatusMessage end = run_end(*c);
  EXPECT_EQ(end.status.last_stop, StopReason::path_complete);
  EXPECT_EQ(end.status.path_index, 725u);
  // A ramp that is not a whole number of cycles is refused.
  pb.ramp_s = 1.01;
  c->send(MsgType::path_pipe_bride, pb);
  EXPECT_NE(error_text(*c, ErrorCode::bad_payload).find("whole"), std::string::npos);
}

TEST_F(IntakeServerTest, StopEndsTheRunAndTelemetryFlows) {
  cycle->tick_us = 2000;  // 7000 samples would take 14 s
  auto c = hello();
  c->send_u32(MsgType::telemetry_subscribe, 20);
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  c->send(MsgType::path_pipe_bride, PathPipeBride{});
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  c->send(MsgType::start, Token{3});
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  Frame f;
  int telemetry = 0;
  while (telemetry < 3 && c->receive(f, 2000, true)) telemetry += f.type == MsgType::telemetry;
  EXPECT_EQ(telemetry, 3);
  c->send(MsgType::stop, Token{4});
  const StatusMessage end = run_end(*c);
  EXPECT_EQ(end.status.last_stop, StopReason::operator_stop);
  EXPECT_LT(end.status.path_index, 7000u);
  EXPECT_EQ(cycle->stops.load(), 1u);
}

TEST_F(FiveDofIntakeTest, NaNSampleIsRejectedNamingItAndNothingStarts) {
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{100, kDt});
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  send_samples(*c, 100, [](int k, WireSample& w) {
    if (k == 92) w.q[1] = std::numeric_limits<double>::quiet_NaN();
  });
  ASSERT_TRUE(c->expect(MsgType::ack, a));  // samples 0-79 are fine; 92 is in the second batch
  const std::string why = error_text(*c, ErrorCode::path_rejected);
  EXPECT_NE(why.find("sample 92"), std::string::npos) << why;
  EXPECT_NE(why.find("finite"), std::string::npos) << why;
  c->send(MsgType::start, Token{1});
  error_text(*c, ErrorCode::no_path);
  EXPECT_EQ(cycle->starts.load(), 0u);
  // And the server still takes a good path on the same connection.
  c->send(MsgType::path_begin, PathBegin{50, kDt});
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  EXPECT_EQ(ring.size(), 0u);  // the rejected path's samples are gone
}

TEST_F(FiveDofIntakeTest, ArcSegmentsMarkTheirSamplesForTheCycle) {
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{300, kDt});
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  PathArc arc;
  arc.count = 2;
  arc.segments[0] = {10, 100, 0.0};
  arc.segments[1] = {150, 299, 9.5};
  c->send(MsgType::path_arc, arc);
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  send_samples(*c, 300, [](int, WireSample&) {});
  for (int b = 0; b < 4; ++b) ASSERT_TRUE(c->expect(MsgType::ack, a));
  c->send_u32(MsgType::path_end, 300);
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  ASSERT_EQ(ring.size(), 300u);
  RingSample rs;
  for (std::uint32_t k = 0; k < 300; ++k) {
    ASSERT_TRUE(ring.pop(rs));
    const bool in_arc = (k >= 10 && k < 100) || (k >= 150 && k < 299);
    EXPECT_EQ(rs.arc, in_arc) << "sample " << k;
    EXPECT_EQ(rs.wire_feed_m_min, k >= 150 && k < 299 ? 9.5F : 0.0F) << "sample " << k;
  }
}

TEST_F(FiveDofIntakeTest, ArcSegmentsOutOfPlaceAreRefused) {
  auto c = hello();
  PathArc arc;
  arc.count = 1;
  arc.segments[0] = {10, 100, 0.0};
  c->send(MsgType::path_arc, arc);  // no path begun
  EXPECT_NE(error_text(*c, ErrorCode::protocol_order).find("between PATH_BEGIN"),
            std::string::npos);
  c->send(MsgType::path_begin, PathBegin{300, kDt});
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  arc.segments[0] = {10, 301, 0.0};
  c->send(MsgType::path_arc, arc);
  std::string why = error_text(*c, ErrorCode::bad_payload);
  EXPECT_NE(why.find("ends at sample 301, beyond the path's 300"), std::string::npos) << why;
  arc.count = 2;
  arc.segments[0] = {10, 100, 0.0};
  arc.segments[1] = {50, 200, 0.0};
  c->send(MsgType::path_arc, arc);
  why = error_text(*c, ErrorCode::bad_payload);
  EXPECT_NE(why.find("overlaps"), std::string::npos) << why;
  c->send_payload(MsgType::path_arc, nullptr, 0);
  why = error_text(*c, ErrorCode::bad_payload);
  EXPECT_NE(why.find("PATH_ARC: bad payload"), std::string::npos) << why;
  send_samples(*c, 80, [](int, WireSample&) {});
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  arc.count = 1;
  c->send(MsgType::path_arc, arc);  // after the first samples
  why = error_text(*c, ErrorCode::protocol_order);
  EXPECT_NE(why.find("and the first PATH_SAMPLES"), std::string::npos) << why;
}

TEST_F(FiveDofIntakeTest, JumpIsRejected) {
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{0, kDt});
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  send_samples(*c, 60, [](int k, WireSample& w) {
    if (k >= 20) w.p[2] += 0.05;
  });
  const std::string why = error_text(*c, ErrorCode::path_rejected);
  EXPECT_NE(why.find("sample 20"), std::string::npos) << why;
  EXPECT_NE(why.find("jumps"), std::string::npos) << why;
}

TEST_F(IntakeServerTest, UnreachablePoseIsRejectedBeforeAnythingMoves) {
  auto c = hello();
  PathPipeBride pb;
  pb.centre = {5.0, 0.6, -0.59};
  c->send(MsgType::path_pipe_bride, pb);
  const std::string why = error_text(*c, ErrorCode::path_rejected, 20000);
  EXPECT_NE(why.find("unreachable"), std::string::npos) << why;
  EXPECT_EQ(ring.size(), 0u);
  c->send(MsgType::start, Token{1});
  error_text(*c, ErrorCode::no_path);
  EXPECT_EQ(cycle->starts.load(), 0u);
}

TEST_F(IntakeServerTest, WrongPeriodIsRejected) {
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{10, 0.004});
  const std::string why = error_text(*c, ErrorCode::bad_period);
  EXPECT_NE(why.find("cycle"), std::string::npos) << why;
}

TEST_F(IntakeServerTest, BadFramesGetErrorsAndTheConnectionKeepsWorking) {
  auto c = hello();
  std::uint8_t frame[kMaxFrame];
  std::uint8_t none[1] = {0};
  // Unknown version: a well-formed frame with version byte 1, the one before (CRC recomputed).
  std::size_t n =
      encode_frame(MsgType::status_req, c->next_sequence(), none, 0, frame, sizeof frame);
  frame[4] = 1;
  const std::uint32_t crc = crc32(frame, kHeaderSize);
  std::memcpy(frame + kHeaderSize, &crc, 4);  // little-endian host
  c->raw(frame, n);
  error_text(*c, ErrorCode::bad_version);
  // Bad CRC.
  n = encode_frame(MsgType::status_req, c->next_sequence(), none, 0, frame, sizeof frame);
  frame[n - 1] ^= 0x55;
  c->raw(frame, n);
  EXPECT_NE(error_text(*c, ErrorCode::bad_frame).find("CRC"), std::string::npos);
  // Unknown type.
  n = encode_frame(static_cast<MsgType>(0x42), c->next_sequence(), none, 0, frame, sizeof frame);
  c->raw(frame, n);
  error_text(*c, ErrorCode::unknown_type);
  // Garbage, then a good request.
  const char junk[] = "GET / HTTP/1.0\r\n\r\n";
  c->raw(reinterpret_cast<const std::uint8_t*>(junk), sizeof junk - 1);
  error_text(*c, ErrorCode::bad_frame);
  // Out-of-order sequence.
  c->skip_sequence();
  c->send_payload(MsgType::status_req, nullptr, 0);
  EXPECT_NE(error_text(*c, ErrorCode::bad_sequence).find("expected"), std::string::npos);
  c->send_payload(MsgType::status_req, nullptr, 0);
  StatusMessage s;
  EXPECT_TRUE(c->expect(MsgType::status, s));
  EXPECT_EQ(s.status.state, ControllerState::idle);
}

TEST_F(IntakeServerTest, ALengthBeyondTheLimitIsRefusedFromTheHeaderAndDropsTheConnection) {
  auto c = hello();
  const std::uint8_t huge[] = {'A', 'W', 'L', 'D', 1, 0x03, 0, 0, 0, 0, 0xFF, 0xFF};
  c->raw(huge, sizeof huge);
  EXPECT_NE(error_text(*c, ErrorCode::limit).find("exceeds"), std::string::npos);
  EXPECT_TRUE(c->wait_closed(5000));
  EXPECT_EQ(server->refusals().oversize.load(), 1u);
}

TEST_F(IntakeServerTest, HelloWithAnotherVersionAndRequestsBeforeHelloAreRefused) {
  TestClient c(server->port());
  ASSERT_TRUE(c.connected());
  c.send_payload(MsgType::status_req, nullptr, 0);
  error_text(c, ErrorCode::not_hello);
  Hello h;
  h.version = 9;
  c.send(MsgType::hello, h);
  EXPECT_NE(error_text(c, ErrorCode::bad_version).find("version 9"), std::string::npos);
  // A second client is served meanwhile.
  auto other = hello();
  other->send_payload(MsgType::status_req, nullptr, 0);
  StatusMessage s;
  EXPECT_TRUE(other->expect(MsgType::status, s));
}

TEST_F(FiveDofIntakeTest, LateRejectionOfAStreamedPathStopsTheRun) {
  cycle->tick_us = 200;
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{0, kDt});
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  const int n = 6000;
  const int bad = 5000;  // beyond the ring's prefill: found while the run streams
  // Send what the credit allows, START, then the rest as the ring drains.
  PathSamples b;
  int k = 0;
  std::uint32_t credit = a.credit;
  bool started = false;
  std::string why;
  while (k < n && why.empty()) {
    if (credit == 0) {
      if (!started) {
        c->send(MsgType::start, Token{9});
        started = true;
      } else {
        c->send_payload(MsgType::status_req, nullptr, 0);
      }
      Frame f;
      ASSERT_TRUE(c->receive(f));
      if (f.type == MsgType::ack) {
        decode(f.payload.data(), f.payload.size(), a);
        credit = a.credit;
      } else if (f.type == MsgType::status) {
        StatusMessage s;
        decode(f.payload.data(), f.payload.size(), s);
        credit = s.credit;
      } else if (f.type == MsgType::error) {
        Error e;
        decode(f.payload.data(), f.payload.size(), e);
        why = e.text.data();
      }
      continue;
    }
    b.first = static_cast<std::uint32_t>(k);
    b.count = 0;
    for (; k < n && b.count < kMaxSamplesPerBatch && b.count < credit; ++k, ++b.count) {
      const PathSample s = pipe_bride_sample(PipeBride{}, k * kDt);
      WireSample& w = b.samples[b.count];
      for (int r = 0; r < 3; ++r) {
        w.p[static_cast<std::size_t>(r)] = s.pose.p(r);
        w.q[static_cast<std::size_t>(r)] = s.pose.R(r, 2) * (k == bad ? -1.0 : 1.0);
      }
    }
    credit -= b.count;
    c->send(MsgType::path_samples, b);
    Frame f;
    ASSERT_TRUE(c->receive(f));
    if (f.type == MsgType::ack) {
      decode(f.payload.data(), f.payload.size(), a);
      credit = a.credit;
    } else if (f.type == MsgType::error) {
      Error e;
      decode(f.payload.data(), f.payload.size(), e);
      why = e.text.data();
    }
  }
  EXPECT_TRUE(started);
  EXPECT_NE(why.find("sample 5000"), std::string::npos) << why;
  const StatusMessage end = run_end(*c);
  EXPECT_EQ(end.status.last_stop, StopReason::operator_stop);
  EXPECT_LT(cycle->executed.load(), static_cast<std::uint32_t>(bad));
}

}  // namespace
}  // namespace arcsym::firmware
