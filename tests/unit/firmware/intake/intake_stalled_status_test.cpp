// The intake while the controller's status cannot be read: the cycle's thread stalled inside a
// publish (a preempted vCPU under load) makes every read of the status board fail. A batch that
// arrives then is held, unread, until the status reads again, and then queued whole: no
// validated sample is lost. (Decided per sample, one failed read mid-batch once read as "run
// over" and silently dropped a sample; the cycle then stopped on the jump.)
#include <gtest/gtest.h>

#include "intake_fixture.hpp"

namespace arcsym::firmware {
namespace {

using namespace protocol;
using IntakeStalledStatus = testing::IntakeFixture;
using testing::Frame;
using testing::kDt;
using testing::TestClient;

/// Waits for two TELEMETRY frames in a row that report `state`: the server's pass that sent the
/// second one watched the run after the first one's read, so it has seen `state` too.
bool seen_twice(TestClient& c, ControllerState state) {
  int in_a_row = 0;
  for (int frames = 0; frames < 500 && in_a_row < 2; ++frames) {
    Frame f;
    if (!c.receive(f, 5000, true)) return false;
    if (f.type != MsgType::telemetry) continue;
    StatusMessage m;
    if (!decode(f.payload.data(), f.payload.size(), m)) return false;
    in_a_row = m.status.state == state ? in_a_row + 1 : 0;
  }
  return in_a_row == 2;
}

TEST_F(IntakeStalledStatus, ABatchDuringAStalledPublishIsHeldThenQueuedWhole) {
  auto c = hello();
  std::uint32_t sent = 0;
  ControllerStatus running;
  // The cycle takes START and runs; the intake must have seen it running (before that, a
  // failed read cannot mean "run over").
  ASSERT_NO_FATAL_FAILURE(start_a_streamed_run(*c, sent, running));
  c->send_u32(MsgType::telemetry_subscribe, 10);
  ASSERT_TRUE(seen_twice(*c, ControllerState::running));
  // The cycle drains 200 samples, then stalls inside its next publish.
  RingSample out;
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(ring.pop(out));
  const std::size_t before = ring.size();
  board.publish_begin();
  PathSamples batch = samples(sent, kMaxSamplesPerBatch, true);
  c->send(MsgType::path_samples, batch);
  // Held while the status cannot be read: no ACK, nothing queued, nothing dropped.
  Ack a;
  EXPECT_FALSE(c->expect(MsgType::ack, a, 300)) << "a batch was taken while the status was unread";
  EXPECT_EQ(ring.size(), before);
  board.publish_end(running);
  ASSERT_TRUE(c->expect(MsgType::ack, a)) << "the held batch was never taken";
  // All 80 queued: the sample the validator held back goes in, and the batch's last is held.
  EXPECT_EQ(ring.size(), before + kMaxSamplesPerBatch);
  EXPECT_EQ(a.validated, sent + kMaxSamplesPerBatch - 1);
}

}  // namespace
}  // namespace arcsym::firmware
