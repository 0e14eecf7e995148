// The intake loop allocates nothing after construction: every allocation is counted on the
// server's thread only (heap_counter.hpp), over a whole session of loads,
// a streamed run, telemetry, status, a rejection and malformed frames.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <thread>

#include "arcsym/firmware/intake_server.hpp"
#include "fake_cycle.hpp"
#include "heap_counter.hpp"
#include "test_client.hpp"

namespace arcsym::firmware {
namespace {

using namespace protocol;

TEST(IntakeNoHeap, AWholeSessionAllocatesNothingOnTheServerThread) {
  WeldctlConfig config;
  config.controller.dt = 0.04;
  config.controller.strategy = Strategy::none;
  config.listen_port = 0;
  WeldPathRing ring;
  CommandMailbox mailbox;
  StatusBoard board;
  testing::FakeCycle cycle(ring, mailbox, board, config.cell.home);
  auto server = std::make_unique<IntakeServer>(config, ring, mailbox, board);
  char err[160];
  ASSERT_TRUE(server->listen(err, sizeof err)) << err;
  std::atomic<bool> quit{false};
  std::atomic<long> counted_polls{0};
  std::thread t([&] {
    arcsym::testing::count_heap(true);
    while (!quit) {
      server->poll_once(1);
      ++counted_polls;
    }
    arcsym::testing::count_heap(false);
  });

  testing::TestClient c(server->port());
  ASSERT_TRUE(c.connected());
  Hello h;
  c.send(MsgType::hello, h);
  HelloAck ha;
  ASSERT_TRUE(c.expect(MsgType::hello_ack, ha));
  c.send_u32(MsgType::telemetry_subscribe, 10);
  Ack a;
  ASSERT_TRUE(c.expect(MsgType::ack, a));
  // A rejected five-DOF path (NaN) and malformed frames.
  c.send(MsgType::path_begin, PathBegin{20, 0.04});
  ASSERT_TRUE(c.expect(MsgType::ack, a));
  PathSamples b;
  b.count = 20;
  for (std::size_t k = 0; k < 20; ++k) b.samples[k] = {{0.1, 0.6, -0.59}, {0.0, 0.0, -1.0}};
  b.samples[7].p[0] = std::numeric_limits<double>::quiet_NaN();
  c.send(MsgType::path_samples, b);
  Error e;
  ASSERT_TRUE(c.expect(MsgType::error, e));
  const char junk[] = "garbage";
  c.raw(reinterpret_cast<const std::uint8_t*>(junk), sizeof junk);
  ASSERT_TRUE(c.expect(MsgType::error, e));
  // A streamed run to its end, with status requests on the way.
  c.send(MsgType::path_pipe_bride, PathPipeBride{});
  ASSERT_TRUE(c.expect(MsgType::ack, a));
  c.send(MsgType::start, Token{1});
  ASSERT_TRUE(c.expect(MsgType::ack, a));
  c.send_payload(MsgType::status_req, nullptr, 0);
  testing::Frame f;
  bool ended = false;
  while (!ended && c.receive(f, 20000)) ended = f.type == MsgType::run_end;
  EXPECT_TRUE(ended);
  quit = true;
  t.join();
  EXPECT_GT(counted_polls.load(), 10);
  EXPECT_EQ(cycle.executed.load(), 7000u);
  EXPECT_EQ(arcsym::testing::heap_allocations(), 0);
}

// The counter counts: an allocation on a counting thread shows up (so a zero above means
// something).
TEST(IntakeNoHeap, TheCounterSeesAnAllocation) {
  const long before = arcsym::testing::heap_allocations();
  std::thread t([] {
    arcsym::testing::count_heap(true);
    // Calls the compiler may not elide (a new-expression it may): operator new inside
    // libstdc++, then malloc itself.
    void* a = ::operator new(64);
    void* (*volatile m)(std::size_t) = std::malloc;
    void* b = m(64);
    arcsym::testing::count_heap(false);
    ::operator delete(a);
    std::free(b);
  });
  t.join();
  EXPECT_EQ(arcsym::testing::heap_allocations(),
            before + (arcsym::testing::heap_counts_malloc() ? 2 : 1));
}

// The same with a key: handshakes (nonces, proofs, the frame key), sealed frames both ways, and
// the refusals (logged) of an unauthenticated client and a tampered frame.
TEST(IntakeNoHeap, AnAuthenticatedSessionAndItsRefusalsAllocateNothing) {
  WeldctlConfig config;
  config.controller.dt = 0.04;
  config.controller.strategy = Strategy::none;
  config.listen_port = 0;
  config.intake_key.bytes.fill(0x5A);
  config.intake_key.set = true;
  WeldPathRing ring;
  CommandMailbox mailbox;
  StatusBoard board;
  testing::FakeCycle cycle(ring, mailbox, board, config.cell.home);
  auto server = std::make_unique<IntakeServer>(config, ring, mailbox, board);
  char err[160];
  ASSERT_TRUE(server->listen(err, sizeof err)) << err;
  std::atomic<bool> quit{false};
  std::thread t([&] {
    arcsym::testing::count_heap(true);
    while (!quit) server->poll_once(1);
    arcsym::testing::count_heap(false);
  });
  {
    testing::TestClient c(server->port());
    ASSERT_TRUE(c.authenticate(config.intake_key));
    Hello h;
    c.send(MsgType::hello, h);
    HelloAck ha;
    ASSERT_TRUE(c.expect(MsgType::hello_ack, ha));
    c.send(MsgType::path_pipe_bride, PathPipeBride{});
    Ack a;
    ASSERT_TRUE(c.expect(MsgType::ack, a));
    c.send_payload(MsgType::status_req, nullptr, 0);
    StatusMessage s;
    ASSERT_TRUE(c.expect(MsgType::status, s));
    std::vector<std::uint8_t> f = c.frame(MsgType::status_req, nullptr, 0);
    f[kHeaderSize] ^= 1;  // the tag
    c.raw(f.data(), f.size());
    EXPECT_TRUE(c.wait_closed(5000));
    testing::TestClient open(server->port());
    open.send(MsgType::hello, h);
    EXPECT_TRUE(open.wait_closed(5000));
  }
  EXPECT_EQ(server->refusals().bad_tag.load(), 1u);
  EXPECT_EQ(server->refusals().unauthenticated.load(), 1u);
  quit = true;
  t.join();
  EXPECT_EQ(arcsym::testing::heap_allocations(), 0);
}

}  // namespace
}  // namespace arcsym::firmware
