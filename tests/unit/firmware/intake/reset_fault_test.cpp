// RESET_FAULT is refused, never silently acknowledged: the cycle cannot clear a fault (only
// weldctl's bring-up re-enables the drives), so the intake answers ERROR command_refused with a
// text that says a restart is needed, posts nothing to the cycle, and the fault stays.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "intake_fixture.hpp"

namespace arcsym::firmware {
namespace {

using namespace protocol;
using testing::TestClient;

class ResetFaultTest : public testing::IntakeFixture {
 protected:
  /// The cycle in fault: drive 3 reported 0x2310.
  void before_listen() override {
    ControllerStatus st = status_at_home(ControllerState::fault);
    st.last_stop = StopReason::drive_fault;
    st.fault_node = 3;
    st.fault_code = 0x2310;
    board.publish(st);
  }
};

TEST_F(ResetFaultTest, InFaultItIsRefusedWithRestartNeededAndNothingReachesTheCycle) {
  auto c = hello();
  c->send(MsgType::reset_fault, Token{42});
  const std::string text = refusal(*c, ErrorCode::command_refused);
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
  c->send(MsgType::reset_fault, Token{7});
  const std::string text = refusal(*c, ErrorCode::command_refused);
  EXPECT_NE(text.find("not in fault"), std::string::npos) << text;
  EXPECT_NE(text.find("restarting weldctl"), std::string::npos) << text;
  CommandRequest r;
  EXPECT_FALSE(mailbox.take(r));
}

TEST_F(ResetFaultTest, ABadPayloadIsABadPayload) {
  auto c = hello();
  const std::uint8_t two[2] = {1, 2};
  c->send_payload(MsgType::reset_fault, two, sizeof two);
  const std::string text = refusal(*c, ErrorCode::bad_payload);
  EXPECT_NE(text.find("RESET_FAULT: bad payload"), std::string::npos) << text;
}

}  // namespace
}  // namespace arcsym::firmware
