// RESET_FAULT is refused, never silently acknowledged: the cycle cannot clear a fault (only
// weldctl's bring-up re-enables the drives), so the intake answers ERROR command_refused with a
// text that says a restart is needed, posts nothing to the cycle, and the fault stays.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "arcsym/firmware/intake_server.hpp"
#include "test_client.hpp"

namespace arcsym::firmware {
namespace {

using namespace protocol;
using testing::TestClient;

class ResetFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config.controller.dt = 0.04;
    config.listen_address = "127.0.0.1";
    config.listen_port = 0;
    publish(ControllerState::fault);
    server = std::make_unique<IntakeServer>(config, ring, mailbox, board);
    char err[160];
    ASSERT_TRUE(server->listen(err, sizeof err)) << err;
    thread = std::thread([this] { server->run(quit); });
  }
  void TearDown() override {
    quit = true;
    if (thread.joinable()) thread.join();
  }

  /// What the cycle would publish: the state, the joints at home.
  void publish(ControllerState s) {
    ControllerStatus st;
    for (int j = 0; j < 6; ++j) st.theta[static_cast<std::size_t>(j)] = config.home(j);
    st.state = s;
    if (s == ControllerState::fault) {
      st.last_stop = StopReason::drive_fault;
      st.fault_node = 3;
      st.fault_code = 0x2310;
    }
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

  /// The next frame must be an ERROR with `code` answering `sequence`: its text.
  static std::string refusal(TestClient& c, ErrorCode code, std::uint32_t sequence) {
    Error e;
    const bool got = c.expect(MsgType::error, e);
    EXPECT_TRUE(got) << "no ERROR within the timeout (got frame type "
                     << static_cast<int>(c.last().type) << ")";
    if (!got) return "(no ERROR)";
    EXPECT_EQ(e.code, code) << e.text.data();
    EXPECT_EQ(e.sequence, sequence);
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

TEST_F(ResetFaultTest, InFaultItIsRefusedWithRestartNeededAndNothingReachesTheCycle) {
  auto c = hello();
  const std::uint32_t seq = c->next_sequence();
  c->send(MsgType::reset_fault, Token{42});
  const std::string text = refusal(*c, ErrorCode::command_refused, seq);
  EXPECT_NE(text.find("RESET_FAULT is not supported"), std::string::npos) << text;
  EXPECT_NE(text.find("restart weldctl"), std::string::npos) << text;
  // The server answered, so it handled the request: nothing was posted to the cycle.
  CommandRequest r;
  EXPECT_FALSE(mailbox.take(r)) << "posted command " << static_cast<int>(r.command);
  // And the fault is still what a client sees.
  c->send_payload(MsgType::status_req, nullptr, 0);
  StatusMessage s;
  ASSERT_TRUE(c->expect(MsgType::status, s));
  EXPECT_EQ(s.status.state, ControllerState::fault);
  EXPECT_EQ(s.status.fault_node, 3);
}

TEST_F(ResetFaultTest, OutsideFaultItIsRefusedToo) {
  publish(ControllerState::idle);
  auto c = hello();
  const std::uint32_t seq = c->next_sequence();
  c->send(MsgType::reset_fault, Token{7});
  const std::string text = refusal(*c, ErrorCode::command_refused, seq);
  EXPECT_NE(text.find("not in fault"), std::string::npos) << text;
  EXPECT_NE(text.find("restarting weldctl"), std::string::npos) << text;
  CommandRequest r;
  EXPECT_FALSE(mailbox.take(r));
}

TEST_F(ResetFaultTest, ABadPayloadIsABadPayload) {
  auto c = hello();
  const std::uint32_t seq = c->next_sequence();
  const std::uint8_t two[2] = {1, 2};
  c->send_payload(MsgType::reset_fault, two, sizeof two);
  const std::string text = refusal(*c, ErrorCode::bad_payload, seq);
  EXPECT_NE(text.find("RESET_FAULT: bad payload"), std::string::npos) << text;
}

}  // namespace
}  // namespace arcsym::firmware
