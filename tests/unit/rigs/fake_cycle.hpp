// A stand-in for weldctl's cycle, as far as the intake can tell: takes commands from the
// mailbox, pops one ring sample per tick while running, publishes statuses the way
// WeldController does (START: last_token, running, last_stop none in one status).
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include "arcsym/firmware/command_mailbox.hpp"
#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/path_ring.hpp"

namespace arcsym::firmware::testing {

class FakeCycle {
 public:
  FakeCycle(WeldPathRing& ring, CommandMailbox& mailbox, StatusBoard& board, const Vec6& home)
      : ring_(ring), mailbox_(mailbox), board_(board) {
    for (int j = 0; j < 6; ++j) status_.theta[static_cast<std::size_t>(j)] = home(j);
    status_.state = ControllerState::idle;
    board_.publish(status_);
    thread_ = std::thread([this] { loop(); });
  }
  ~FakeCycle() {
    quit_ = true;
    thread_.join();
  }
  /// Microseconds between ticks (a slow cycle lets a test STOP mid-path).
  std::atomic<int> tick_us{20};
  std::atomic<std::uint32_t> starts{0};
  std::atomic<std::uint32_t> stops{0};
  std::atomic<std::uint32_t> executed{0};  ///< samples popped over all runs

 private:
  void loop() {
    while (!quit_) {
      CommandRequest c;
      if (mailbox_.take(c)) {
        status_.last_token = c.token;
        if (c.command == Command::start && status_.state == ControllerState::idle) {
          ++starts;
          status_.state = ControllerState::running;
          status_.last_stop = StopReason::none;
          status_.path_index = 0;
          status_.path_length = c.path_length;
        } else if (c.command == Command::stop && status_.state == ControllerState::running) {
          ++stops;
          end(StopReason::operator_stop);
        }
      }
      if (status_.state == ControllerState::running) {
        RingSample rs;
        if (!ring_.pop(rs)) {
          const bool complete =
              status_.path_length != 0 && status_.path_index >= status_.path_length;
          end(complete ? StopReason::path_complete : StopReason::path_underrun);
        } else {
          ++executed;
          status_.path_index = rs.index + 1;
          if (rs.last) end(StopReason::path_complete);
        }
      }
      board_.publish(status_);
      std::this_thread::sleep_for(std::chrono::microseconds(tick_us.load()));
    }
  }
  void end(StopReason r) {
    status_.last_stop = r;
    status_.state = ControllerState::idle;
    ring_.clear();
  }

  WeldPathRing& ring_;
  CommandMailbox& mailbox_;
  StatusBoard& board_;
  ControllerStatus status_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace arcsym::firmware::testing
