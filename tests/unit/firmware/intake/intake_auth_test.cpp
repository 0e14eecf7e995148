// The authenticated intake on 127.0.0.1 against a fake cycle: only the right key gets in, and
// every frame that is not the handshake or not sealed, replayed, reordered or tampered with
// drops the connection; the limits drop clients that send too much, too little or read nothing.
// Each test names the check whose removal makes it fail.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "fake_cycle.hpp"
#include "intake_on_loopback.hpp"

namespace arcsym::firmware {
namespace {

using namespace protocol;
using testing::FakeCycle;
using testing::TestClient;

IntakeKey make_key(std::uint8_t seed) {
  IntakeKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i)
    k.bytes[i] = static_cast<std::uint8_t>(seed + 7 * i);
  k.set = true;
  return k;
}

/// Waits (bounded) until a refusal counter moves: the event a test needs, not a sleep.
bool wait_count(const std::atomic<std::uint32_t>& n, std::uint32_t at_least, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (n.load() < at_least) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

class IntakeAuthTest : public testing::IntakeOnLoopback {
 protected:
  void configure(WeldctlConfig& c) override { c.intake_key = key; }
  void before_listen() override {
    cycle = std::make_unique<FakeCycle>(ring, mailbox, board, config.cell.home);
  }

  /// Connected, authenticated and past HELLO.
  std::unique_ptr<TestClient> session() { return hello(&key); }

  static bool status_answered(TestClient& c) {
    c.send_payload(MsgType::status_req, nullptr, 0);
    StatusMessage s;
    return c.expect(MsgType::status, s);
  }

  const IntakeRefusals& refused() const { return server->refusals(); }

  IntakeKey key = make_key(1);
  std::unique_ptr<FakeCycle> cycle;
};

TEST_F(IntakeAuthTest, TheRightKeyGetsInAndIsServed) {
  auto c = session();
  EXPECT_TRUE(status_answered(*c));
  EXPECT_TRUE(status_answered(*c));  // sequence numbers advance on both sides
}

// Check: the server verifies AUTH_PROOF (and the client, the server's proof).
TEST_F(IntakeAuthTest, AWrongKeyIsRefusedByBothSides) {
  TestClient c(server->port());
  ASSERT_TRUE(c.connected());
  EXPECT_FALSE(c.authenticate(make_key(2), true));  // the server does not prove key 2
  Error e;
  ASSERT_TRUE(c.expect(MsgType::error, e));
  EXPECT_EQ(e.code, ErrorCode::auth_failed) << e.text.data();
  EXPECT_TRUE(c.wait_closed(5000));
  EXPECT_EQ(refused().bad_proof.load(), 1u);
}

// Check: without the handshake nothing but AUTH_HELLO is taken.
TEST_F(IntakeAuthTest, AClientWithoutTheKeyIsToldAndDropped) {
  TestClient c(server->port());
  ASSERT_TRUE(c.connected());
  Hello h;
  c.send(MsgType::hello, h);
  Error e;
  ASSERT_TRUE(c.expect(MsgType::error, e));
  EXPECT_EQ(e.code, ErrorCode::auth_required);
  EXPECT_NE(std::string(e.text.data()).find("--key"), std::string::npos) << e.text.data();
  EXPECT_TRUE(c.wait_closed(5000));
  EXPECT_EQ(refused().unauthenticated.load(), 1u);
  // Garbage instead of a frame is no better.
  TestClient g(server->port());
  const char junk[] = "GET / HTTP/1.0\r\n\r\n";
  g.raw(reinterpret_cast<const std::uint8_t*>(junk), sizeof junk - 1);
  EXPECT_TRUE(g.wait_closed(5000));
  EXPECT_EQ(refused().unauthenticated.load(), 2u);
}

// Check: every frame after the handshake must carry its tag.
TEST_F(IntakeAuthTest, AnUnsealedFrameAfterTheHandshakeDropsTheConnection) {
  auto c = session();
  c->send_plain(MsgType::status_req, nullptr, 0);
  EXPECT_TRUE(c->wait_closed(5000));
  EXPECT_EQ(refused().bad_tag.load(), 1u);
}

// Check: the tag covers the payload (and the CRC, recomputed here, is no protection).
TEST_F(IntakeAuthTest, ATamperedFrameDropsTheConnection) {
  auto c = session();
  std::uint8_t p[4];
  encode_u32(1000, p, sizeof p);
  std::vector<std::uint8_t> f = c->frame(MsgType::telemetry_subscribe, p, sizeof p);
  f[kHeaderSize] ^= 0x01;  // 1000 ms -> 1001 ms
  const std::uint32_t crc = crc32(f.data(), f.size() - kCrcSize);
  std::memcpy(f.data() + f.size() - kCrcSize, &crc, 4);  // little-endian host
  c->raw(f.data(), f.size());
  EXPECT_TRUE(c->wait_closed(5000));
  EXPECT_EQ(refused().bad_tag.load(), 1u);
}

// Check: the sequence number must be the next one (a whole valid frame sent again).
TEST_F(IntakeAuthTest, AReplayedFrameDropsTheConnection) {
  auto c = session();
  const std::vector<std::uint8_t> f = c->frame(MsgType::status_req, nullptr, 0);
  c->raw(f.data(), f.size());
  StatusMessage s;
  ASSERT_TRUE(c->expect(MsgType::status, s));
  c->raw(f.data(), f.size());
  EXPECT_TRUE(c->wait_closed(5000));
  EXPECT_EQ(refused().bad_sequence.load(), 1u);
}

// Check: the frame key is the connection's own (fresh nonces from both sides): a frame recorded
// on one connection, at the very sequence number the other expects, does not pass on another.
TEST_F(IntakeAuthTest, AFrameReplayedFromAnotherConnectionDropsIt) {
  auto a = session();
  auto b = session();
  const std::vector<std::uint8_t> f = a->frame(MsgType::status_req, nullptr, 0);
  a->raw(f.data(), f.size());
  StatusMessage s;
  ASSERT_TRUE(a->expect(MsgType::status, s));
  b->raw(f.data(), f.size());  // b expects this very sequence number next
  EXPECT_TRUE(b->wait_closed(5000));
  EXPECT_EQ(refused().bad_tag.load(), 1u);
  EXPECT_TRUE(status_answered(*a));  // the other connection is unharmed
}

// Check: frames out of order are refused, not resynchronised as on an open intake.
TEST_F(IntakeAuthTest, ReorderedFramesDropTheConnection) {
  auto c = session();
  const std::vector<std::uint8_t> first = c->frame(MsgType::status_req, nullptr, 0);
  const std::vector<std::uint8_t> second = c->frame(MsgType::status_req, nullptr, 0);
  c->raw(second.data(), second.size());
  c->raw(first.data(), first.size());
  EXPECT_TRUE(c->wait_closed(5000));
  EXPECT_EQ(refused().bad_sequence.load(), 1u);
}

class IntakeLimitsTest : public IntakeAuthTest {
 protected:
  void configure(WeldctlConfig& c) override {
    IntakeAuthTest::configure(c);
    c.intake_limits.max_clients = 2;
    c.intake_limits.max_frame_bytes = 1024;
    c.intake_limits.handshake_timeout_ms = 300;
    c.intake_limits.frame_timeout_ms = 300;
    c.intake_limits.send_timeout_ms = 300;
  }
};

// Check: server.max_frame_bytes, from the header alone.
TEST_F(IntakeLimitsTest, AFrameBeyondTheSizeLimitDropsTheConnection) {
  auto c = session();
  PathSamples b;  // 21 samples: 1014 bytes of payload, 1046 sealed, 1062 framed
  b.count = 21;
  EXPECT_TRUE(status_answered(*c));  // a frame within the limit passes
  c->send(MsgType::path_samples, b);
  EXPECT_TRUE(c->wait_closed(5000));
  EXPECT_EQ(refused().oversize.load(), 1u);
}

// Check: server.handshake_timeout_ms.
TEST_F(IntakeLimitsTest, AConnectionThatNeverAuthenticatesIsDropped) {
  TestClient c(server->port());
  ASSERT_TRUE(c.connected());
  EXPECT_TRUE(c.wait_closed(10000));
  EXPECT_EQ(refused().handshake_timeout.load(), 1u);
}

// Check: server.frame_timeout_ms (a client writing one byte at a time never finishes a frame).
TEST_F(IntakeLimitsTest, AClientTricklingBytesIsDropped) {
  auto c = session();
  PathSamples b;
  b.count = 10;
  std::uint8_t p[kMaxPayload];
  const std::vector<std::uint8_t> f = c->frame(MsgType::path_samples, p, encode(b, p, sizeof p));
  for (std::size_t k = 0; k < f.size() && refused().trickle.load() == 0; ++k) {
    c->raw(&f[k], 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the client's pace
  }
  EXPECT_TRUE(c->wait_closed(5000));
  EXPECT_EQ(refused().trickle.load(), 1u);
}

// Check: server.send_timeout_ms (telemetry can be dropped, so only the stall shows it).
TEST_F(IntakeLimitsTest, AClientThatReadsNothingIsDropped) {
  TestClient c(server->port(), 4096);
  ASSERT_TRUE(c.authenticate(key));
  Hello h;
  c.send(MsgType::hello, h);
  HelloAck a;
  ASSERT_TRUE(c.expect(MsgType::hello_ack, a));
  c.send_u32(MsgType::telemetry_subscribe, 10);  // and never read again
  EXPECT_TRUE(wait_count(refused().not_reading, 1, 60000));
  EXPECT_TRUE(c.wait_closed(10000));
}

// Check: the reply that cannot be queued (the send buffer full) drops the client.
TEST_F(IntakeLimitsTest, AClientFloodingRequestsWithoutReadingIsDropped) {
  TestClient c(server->port(), 4096);
  ASSERT_TRUE(c.authenticate(key));
  Hello h;
  c.send(MsgType::hello, h);
  HelloAck a;
  ASSERT_TRUE(c.expect(MsgType::hello_ack, a));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (refused().not_reading.load() == 0 && std::chrono::steady_clock::now() < deadline) {
    const std::vector<std::uint8_t> f = c.frame(MsgType::status_req, nullptr, 0);
    pollfd p{c.fd(), POLLOUT, 0};
    if (::poll(&p, 1, 100) == 1 && ::send(c.fd(), f.data(), f.size(), MSG_NOSIGNAL) <= 0) break;
  }
  EXPECT_GE(refused().not_reading.load(), 1u);
  EXPECT_TRUE(c.wait_closed(10000));
}

// Check: server.max_clients; and a connection still before the handshake yields to a newcomer.
TEST_F(IntakeLimitsTest, ConnectionsAtOnceAreBounded) {
  auto a = session();
  auto b = session();
  TestClient third(server->port());
  Error e;
  ASSERT_TRUE(third.expect(MsgType::error, e));
  EXPECT_EQ(e.code, ErrorCode::busy);
  EXPECT_TRUE(third.wait_closed(5000));
  EXPECT_EQ(refused().too_many.load(), 1u);
}

TEST_F(IntakeLimitsTest, AConnectionStillInTheHandshakeYieldsToANewcomer) {
  auto a = session();
  // Half a handshake: accepted and answered, never finished.
  TestClient half(server->port());
  AuthHello h;
  half.send(MsgType::auth_hello, h);
  AuthChallenge ch;
  ASSERT_TRUE(half.expect(MsgType::auth_challenge, ch));
  // A connection that young is not evicted yet (a real client needs its round trips): let it age.
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  TestClient next(server->port());
  EXPECT_TRUE(next.authenticate(key));
  EXPECT_TRUE(half.wait_closed(5000));
  EXPECT_EQ(refused().too_many.load(), 1u);
  EXPECT_TRUE(status_answered(*a));
}

}  // namespace
}  // namespace arcsym::firmware

namespace arcsym::firmware {
namespace {

class IntakeIdleTest : public IntakeAuthTest {
 protected:
  void configure(WeldctlConfig& c) override {
    IntakeAuthTest::configure(c);
    c.intake_limits.idle_timeout_ms = 300;
  }
};

// Check: server.idle_timeout_ms (past the handshake, no frame, no telemetry subscribed).
TEST_F(IntakeIdleTest, AnIdleClientIsDropped) {
  auto c = session();
  EXPECT_TRUE(c->wait_closed(10000));
  EXPECT_EQ(refused().idle.load(), 1u);
}

}  // namespace
}  // namespace arcsym::firmware
