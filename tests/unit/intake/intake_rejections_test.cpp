// Intake rejections that had no test, each answered with its ERROR code and text to the request
// that caused it (a timeout is a failure): samples without PATH_BEGIN, a wrong first index, each
// PATH_END error, another client loading, a controller not idle, a bad sample period, a bad
// telemetry period, START without a path. The cycle is a published status (idle or fault).
#include <gtest/gtest.h>

#include <atomic>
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

  /// `count` pipe-bride samples from index `first`, as one PATH_SAMPLES.
  static PathSamples samples(std::uint32_t first, std::uint16_t count) {
    PathSamples m;
    m.first = first;
    m.count = count;
    for (std::uint16_t k = 0; k < count; ++k) {
      const PathSample s = pipe_bride_sample(PipeBride{}, (first + k) * kDt);
      for (int i = 0; i < 3; ++i) {
        m.samples[k].p[static_cast<std::size_t>(i)] = s.pose.p(i);
        m.samples[k].q[static_cast<std::size_t>(i)] = s.pose.R(i, 2);
      }
    }
    return m;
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

}  // namespace
}  // namespace arcsym::firmware
