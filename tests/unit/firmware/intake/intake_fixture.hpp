// The intake server on 127.0.0.1 (intake_on_loopback.hpp) with no cycle: the test publishes the
// controller's status, reads the mailbox and, where it plays the cycle, pops the ring. Helpers
// for a session: HELLO, PATH_BEGIN, sample batches, filling the credit, the next command posted,
// an ERROR answering the last request.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "arcsym/kinematics/pipe_bride.hpp"
#include "intake_on_loopback.hpp"

namespace arcsym::firmware::testing {

using namespace protocol;

class IntakeFixture : public IntakeOnLoopback {
 protected:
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

  /// A streamed run under way: PATH_BEGIN of a long path, held samples up to the credit (the
  /// ring full), START taken from the mailbox, and the cycle's status `running` with its token
  /// published. `sent`: the samples sent; `running`: the status published.
  void start_a_streamed_run(TestClient& c, std::uint32_t& sent, ControllerStatus& running) {
    c.send(MsgType::path_begin, PathBegin{10000, kDt});
    Ack a;
    ASSERT_TRUE(c.expect(MsgType::ack, a));
    sent = fill_the_credit(c, a.credit);
    c.send(MsgType::start, Token{1});
    ASSERT_TRUE(c.expect(MsgType::ack, a));
    CommandRequest r;
    ASSERT_TRUE(next_command(r));
    ASSERT_EQ(r.command, Command::start);
    running.state = ControllerState::running;
    running.last_token = r.token;
    board.publish(running);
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
};

}  // namespace arcsym::firmware::testing
