// Intake rejections that had no test, each answered with its ERROR code and text to the request
// that caused it (a timeout is a failure): samples without PATH_BEGIN, a wrong first index, each
// PATH_END error, another client loading, a controller not idle (on PATH_BEGIN and on START), a
// bad sample period, a bad telemetry period, START without a path, samples beyond the credit, a
// mailbox the cycle has not emptied, and a client that leaves while loading or streaming. The
// cycle is a published status (idle or fault) and the mailbox the test reads.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "arcsym/firmware/intake_server.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "test_client.hpp"

namespace arcsym::firmware {
namespace {

using namespace protocol;
using testing::TestClient;

constexpr double kDt = 0.04;

class IntakeRejections : public ::testing::Test {
 protected:
  void SetUp() override {
    config.controller.dt = kDt;
    config.controller.strategy = Strategy::none;
    config.listen_address = "127.0.0.1";
    config.listen_port = 0;
    publish(ControllerState::idle);
    server = std::make_unique<IntakeServer>(config, ring, mailbox, board);
    char err[160];
    ASSERT_TRUE(server->listen(err, sizeof err)) << err;
    thread = std::thread([this] { server->run(quit); });
  }
  void TearDown() override {
    quit = true;
    if (thread.joinable()) thread.join();
  }

  void publish(ControllerState s) {
    ControllerStatus st;
    for (int j = 0; j < 6; ++j) st.theta[static_cast<std::size_t>(j)] = config.home(j);
    st.state = s;
    board.publish(st);
  }

  std::unique_ptr<TestClient> hello() {
    auto c = std::make_unique<TestClient>(server->port());
    EXPECT_TRUE(c->connected());
    Hello h;
    std::strcpy(h.client.data(), "test");
    c->send(MsgType::hello, h);
    HelloAck a;
    EXPECT_TRUE(c->expect(MsgType::hello_ack, a));
    return c;
  }

  /// Sends PATH_BEGIN and expects its ACK.
  static void begin(TestClient& c, std::uint32_t total) {
    c.send(MsgType::path_begin, PathBegin{total, kDt});
    Ack a;
    ASSERT_TRUE(c.expect(MsgType::ack, a)) << "PATH_BEGIN not acknowledged";
  }

  /// `count` pipe-bride samples from index `first`, as one PATH_SAMPLES; with `held`, the
  /// path's start pose held instead (a path as long as wanted that stays within the limits).
  static PathSamples samples(std::uint32_t first, std::uint16_t count, bool held = false) {
    PathSamples m;
    m.first = first;
    m.count = count;
    for (std::uint16_t k = 0; k < count; ++k) {
      const PathSample s = pipe_bride_sample(PipeBride{}, held ? 0.0 : (first + k) * kDt);
      for (int i = 0; i < 3; ++i) {
        m.samples[k].p[static_cast<std::size_t>(i)] = s.pose.p(i);
        m.samples[k].q[static_cast<std::size_t>(i)] = s.pose.R(i, 2);
      }
    }
    return m;
  }

  /// Loads a whole two-sample path: PATH_BEGIN, PATH_SAMPLES, PATH_END, each acknowledged.
  static void load(TestClient& c) {
    begin(c, 2);
    c.send(MsgType::path_samples, samples(0, 2));
    Ack a;
    ASSERT_TRUE(c.expect(MsgType::ack, a)) << "PATH_SAMPLES not acknowledged";
    c.send_u32(MsgType::path_end, 2);
    ASSERT_TRUE(c.expect(MsgType::ack, a)) << "PATH_END not acknowledged";
  }

  /// Sends held samples in full batches, each acknowledged, until the credit the ACKs grant is
  /// spent (the ring is full): the samples sent.
  static std::uint32_t fill_the_credit(TestClient& c, std::uint32_t credit) {
    std::uint32_t sent = 0;
    for (int batch = 0; batch < 100 && credit > 0; ++batch) {
      const auto n =
          static_cast<std::uint16_t>(std::min<std::uint32_t>(credit, kMaxSamplesPerBatch));
      c.send(MsgType::path_samples, samples(sent, n, true));
      Ack a;
      EXPECT_TRUE(c.expect(MsgType::ack, a)) << "batch at " << sent << " not acknowledged";
      sent += n;
      credit = a.credit;
    }
    return sent;
  }

  /// The next command the intake posts, within `ms` (false when none comes).
  bool next_command(CommandRequest& r, int ms = 5000) {
    for (int waited = 0; waited < ms; waited += 5) {
      if (mailbox.take(r)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  /// The next frame must be an ERROR with `code` answering the last request sent: its text.
  static std::string refusal(TestClient& c, ErrorCode code) {
    const std::uint32_t seq = c.next_sequence() - 1;
    Error e;
    const bool got = c.expect(MsgType::error, e);
    EXPECT_TRUE(got) << "no ERROR within the timeout (got frame type "
                     << static_cast<int>(c.last().type) << ")";
    if (!got) return "(no ERROR)";
    EXPECT_EQ(e.code, code) << e.text.data();
    EXPECT_EQ(e.sequence, seq) << e.text.data();
    return e.text.data();
  }

  WeldctlConfig config;
  WeldPathRing ring;
  CommandMailbox mailbox;
  StatusBoard board;
  std::unique_ptr<IntakeServer> server;
  std::atomic<bool> quit{false};
  std::thread thread;
};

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
  c->send(MsgType::path_begin, PathBegin{10000, kDt});
  Ack a;
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  fill_the_credit(*c, a.credit);  // a long path whose validated part fills the ring
  c->send(MsgType::start, Token{1});
  ASSERT_TRUE(c->expect(MsgType::ack, a));
  CommandRequest r;
  ASSERT_TRUE(next_command(r));
  ASSERT_EQ(r.command, Command::start);
  // The cycle takes START and runs.
  ControllerStatus st;
  st.state = ControllerState::running;
  st.last_token = r.token;
  board.publish(st);
  c.reset();  // the host leaves with most of the path unsent: the ring would run dry
  ASSERT_TRUE(next_command(r)) << "no STOP after the streaming client left";
  EXPECT_EQ(r.command, Command::stop);
  EXPECT_EQ(r.reason, StopReason::host_lost);
}

}  // namespace
}  // namespace arcsym::firmware
