// The intake server on 127.0.0.1 (an ephemeral port), its thread started in SetUp and joined
// in TearDown, with the cycle's side in the test's hands: the ring, the mailbox and the status
// board. Fixtures change the configuration (configure) and say what stands behind the ring
// before the server listens (before_listen: a published status, a fake cycle).
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <thread>

#include "arcsym/firmware/intake_server.hpp"
#include "test_client.hpp"

namespace arcsym::firmware::testing {

/// The cycle the intake tests configure: coarse, so that dry runs stay short.
constexpr double kDt = 0.04;

class IntakeOnLoopback : public ::testing::Test {
 protected:
  /// The test's changes to the defaults: cycle kDt, no avoidance, 127.0.0.1, port 0.
  virtual void configure(WeldctlConfig&) {}
  /// What the intake finds behind the ring when it starts; by default the cycle's idle
  /// status with the joints at home.
  virtual void before_listen() { publish(ControllerState::idle); }

  void SetUp() override {
    config.controller.dt = kDt;
    config.controller.strategy = Strategy::none;
    config.listen_address = "127.0.0.1";
    config.listen_port = 0;
    configure(config);
    before_listen();
    server = std::make_unique<IntakeServer>(config, ring, mailbox, board);
    char err[160];
    ASSERT_TRUE(server->listen(err, sizeof err)) << err;
    ASSERT_NE(server->port(), 0);
    thread = std::thread([this] { server->run(quit); });
  }
  void TearDown() override {
    quit = true;
    if (thread.joinable()) thread.join();
  }

  /// What the cycle would publish in state `s`, the joints at home.
  ControllerStatus status_at_home(ControllerState s) const {
    ControllerStatus st;
    for (int j = 0; j < 6; ++j) st.theta[static_cast<std::size_t>(j)] = config.cell.home(j);
    st.state = s;
    return st;
  }
  void publish(ControllerState s) { board.publish(status_at_home(s)); }

  /// A client connected and past HELLO; with `key`, after the authentication handshake.
  /// `ack`, when given, receives the HELLO_ACK.
  std::unique_ptr<TestClient> hello(const protocol::IntakeKey* key = nullptr,
                                    protocol::HelloAck* ack = nullptr) {
    auto c = std::make_unique<TestClient>(server->port());
    EXPECT_TRUE(c->connected());
    if (key) {
      EXPECT_TRUE(c->authenticate(*key));
    }
    protocol::Hello h;
    std::strcpy(h.client.data(), "test");
    c->send(protocol::MsgType::hello, h);
    protocol::HelloAck a;
    EXPECT_TRUE(c->expect(protocol::MsgType::hello_ack, a));
    if (ack) *ack = a;
    return c;
  }

  WeldctlConfig config;
  WeldPathRing ring;
  CommandMailbox mailbox;
  StatusBoard board;
  std::unique_ptr<IntakeServer> server;
  std::atomic<bool> quit{false};
  std::thread thread;
};

}  // namespace arcsym::firmware::testing
