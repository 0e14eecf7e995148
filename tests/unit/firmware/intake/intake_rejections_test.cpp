// Intake rejections that had no test, each answered with its ERROR code and text to the request
// that caused it (a timeout is a failure): samples without PATH_BEGIN, a wrong first index, each
// PATH_END error, another client loading, a controller not idle (on PATH_BEGIN and on START), a
// bad sample period, a bad telemetry period, START without a path, samples beyond the credit, a
// mailbox the cycle has not emptied, and a client that leaves while loading or streaming. The
// cycle is a published status (idle or fault) and the mailbox the test reads.
#include <gtest/gtest.h>

#include <string>

#include "intake_fixture.hpp"

namespace arcsym::firmware {
namespace {

using namespace protocol;
using IntakeRejections = testing::IntakeFixture;
using testing::kDt;
using testing::TestClient;

TEST_F(IntakeRejections, SamplesWithoutPathBegin) {
  auto c = hello();
  c->send(MsgType::path_samples, samples(0, 2));
  EXPECT_EQ(refusal(*c, ErrorCode::protocol_order), "PATH_SAMPLES without PATH_BEGIN");
}

TEST_F(IntakeRejections, AWrongFirstIndex) {
  auto c = hello();
  begin(*c, 10);
  c->send(MsgType::path_samples, samples(3, 1));
  EXPECT_EQ(refusal(*c, ErrorCode::bad_payload), "PATH_SAMPLES: first index 3, expected 0 of 10");
}

TEST_F(IntakeRejections, MoreSamplesThanAnnounced) {
  auto c = hello();
  begin(*c, 2);
  c->send(MsgType::path_samples, samples(0, 3));
  EXPECT_EQ(refusal(*c, ErrorCode::bad_payload), "PATH_SAMPLES: first index 0, expected 0 of 2");
}

TEST_F(IntakeRejections, PathEndWithoutAPath) {
  auto c = hello();
  c->send_u32(MsgType::path_end, 0);
  EXPECT_EQ(refusal(*c, ErrorCode::protocol_order), "PATH_END without a path");
}

TEST_F(IntakeRejections, PathEndWithAnotherCount) {
  auto c = hello();
  begin(*c, 10);
  c->send(MsgType::path_samples, samples(0, 2));
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  c->send_u32(MsgType::path_end, 5);
  EXPECT_EQ(refusal(*c, ErrorCode::bad_payload),
            "PATH_END says 5 samples, 2 received of 10 announced");
  c->send_u32(MsgType::path_end, 2);  // the count is right, the announced total is not
  EXPECT_EQ(refusal(*c, ErrorCode::bad_payload),
            "PATH_END says 2 samples, 2 received of 10 announced");
}

TEST_F(IntakeRejections, AnotherClientIsLoading) {
  auto a = hello();
  auto b = hello();
  begin(*a, 10);
  b->send(MsgType::path_begin, PathBegin{10, kDt});
  EXPECT_EQ(refusal(*b, ErrorCode::busy), "another client is loading a path");
}

TEST_F(IntakeRejections, NotIdleOnPathBegin) {
  publish(ControllerState::fault);
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{10, kDt});
  const std::string text = refusal(*c, ErrorCode::not_idle);
  EXPECT_NE(text.find("not idle"), std::string::npos) << text;
  EXPECT_NE(text.find("fault"), std::string::npos) << text;
}

TEST_F(IntakeRejections, ASamplePeriodThatIsNotTheCycle) {
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{10, 0.004});
  const std::string text = refusal(*c, ErrorCode::bad_period);
  EXPECT_NE(text.find("sample period 0.004 s differs from the controller's cycle 0.04 s"),
            std::string::npos)
      << text;
}

TEST_F(IntakeRejections, ATelemetryPeriodBelowTenMilliseconds) {
  auto c = hello();
  c->send_u32(MsgType::telemetry_subscribe, 5);
  EXPECT_EQ(refusal(*c, ErrorCode::bad_payload), "TELEMETRY_SUBSCRIBE: period 0 (off) or >= 10 ms");
}

TEST_F(IntakeRejections, StartWithoutAPath) {
  auto c = hello();
  c->send(MsgType::start, Token{1});
  EXPECT_EQ(refusal(*c, ErrorCode::no_path), "no path loaded by this client");
  CommandRequest r;
  EXPECT_FALSE(mailbox.take(r));
}

TEST_F(IntakeRejections, NotIdleOnStart) {
  auto c = hello();
  load(*c);
  publish(ControllerState::fault);  // the cycle faulted after the path was validated
  c->send(MsgType::start, Token{1});
  const std::string text = refusal(*c, ErrorCode::not_idle);
  EXPECT_NE(text.find("controller is fault, not idle"), std::string::npos) << text;
  CommandRequest r;
  EXPECT_FALSE(mailbox.take(r));  // nothing posted
}

TEST_F(IntakeRejections, AMailboxTheCycleHasNotEmptied) {
  auto c = hello();
  load(*c);
  CommandRequest earlier;
  earlier.command = Command::stop;
  ASSERT_TRUE(mailbox.post(earlier));  // a command the cycle has not taken yet
  c->send(MsgType::start, Token{1});
  EXPECT_EQ(refusal(*c, ErrorCode::command_refused),
            "the cycle has not taken the previous command yet");
  CommandRequest r;
  ASSERT_TRUE(mailbox.take(r));
  EXPECT_EQ(r.command, Command::stop);  // the earlier one, not overwritten by START
  // Once the mailbox is free, the same START goes through.
  c->send(MsgType::start, Token{2});
  Ack a;
  EXPECT_TRUE(c->expect(MsgType::ack, a));
  ASSERT_TRUE(mailbox.take(r));
  EXPECT_EQ(r.command, Command::start);
}

TEST_F(IntakeRejections, SamplesBeyondTheCredit) {
  auto c = hello();
  c->send(MsgType::path_begin, PathBegin{10000, kDt});
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  const std::uint32_t sent = fill_the_credit(*c, a.credit);
  // A ring's worth: 4095 validated into the ring, its last slot kept for the sample the
  // validator still holds back (its twist needs the next).
  EXPECT_EQ(sent, kPathRingCapacity);
  EXPECT_EQ(ring.size(), kPathRingCapacity - 1);
  c->send(MsgType::path_samples, samples(sent, 2, true));
  EXPECT_EQ(refusal(*c, ErrorCode::protocol_order),
            "2 samples beyond the credit of 0: send START to drain the ring");
}

TEST_F(IntakeRejections, AClientThatLeavesWhileLoadingFreesTheIntake) {
  auto a = hello();
  begin(*a, 10);
  a->send(MsgType::path_samples, samples(0, 4));
  Ack ack;
  ASSERT_TRUE(a->expect(MsgType::ack, ack));
  a.reset();  // gone with six samples still to come
  // Another client may load as soon as the intake has seen the first one leave: until then its
  // PATH_BEGIN is refused as busy; never accepted before, never refused for good after.
  auto b = hello();
  bool accepted = false;
  for (int tries = 0; tries < 500 && !accepted; ++tries) {
    b->send(MsgType::path_begin, PathBegin{10, kDt});
    if (b->expect(MsgType::ack, ack)) {
      accepted = true;
    } else {
      ASSERT_EQ(b->last().type, MsgType::error);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  EXPECT_TRUE(accepted) << "the path of a client that left still holds the intake";
  // And the new path starts at index 0: nothing of the old one was kept.
  b->send(MsgType::path_samples, samples(0, 2));
  EXPECT_TRUE(b->expect(MsgType::ack, ack));
  CommandRequest r;
  EXPECT_FALSE(mailbox.take(r));  // nothing was running, so nothing to stop
}

TEST_F(IntakeRejections, AClientThatLeavesWhileStreamingStopsTheRun) {
  auto c = hello();
  std::uint32_t sent = 0;
  ControllerStatus running;
  // A long path whose validated part fills the ring; the cycle takes START and runs.
  ASSERT_NO_FATAL_FAILURE(start_a_streamed_run(*c, sent, running));
  c.reset();  // the host leaves with most of the path unsent: the ring would run dry
  CommandRequest r;
  ASSERT_TRUE(next_command(r)) << "no STOP after the streaming client left";
  EXPECT_EQ(r.command, Command::stop);
  EXPECT_EQ(r.reason, StopReason::host_lost);
}

}  // namespace
}  // namespace arcsym::firmware
