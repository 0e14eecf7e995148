// One emulated CiA 402 servo drive as a CANopen node: NMT slave, SDO server for its object
// dictionary, RPDO1/TPDO1 on SYNC, heartbeat producer, EMCY producer. Pure logic: frames in,
// frames out, time passed in by the caller (the socket loop reads CLOCK_MONOTONIC; tests pass
// simulated time). It trusts nothing: every frame is validated and malformed ones are ignored
// and counted, every SDO write is range-checked, every target is checked before it is used.
#pragma once

#include <cstdint>
#include <vector>

#include "arcsym/hal/canopen/cia402.hpp"
#include "arcsym/hal/canopen/codec.hpp"

namespace puma_drives {

using arcsym::hal::canopen::Cia402State;
using arcsym::hal::canopen::Frame;
using arcsym::hal::canopen::NmtState;

// Motion and supervision limits, all on the motor side in encoder counts.
struct AxisLimits {
  double max_velocity = 300'000.0;        // counts/s
  double max_acceleration = 3'000'000.0;  // counts/s^2
  double quick_stop_deceleration = 6'000'000.0;
  std::int32_t min_position = -2'000'000'000;     // 0x607D:1
  std::int32_t max_position = 2'000'000'000;      // 0x607D:2
  std::uint32_t following_error_window = 20'000;  // 0x6065 default
  // A target may move at most this many periods' worth of max_velocity between two SYNCs
  // (plus 2 counts of rounding); beyond that it is a jump and the drive faults.
  double max_step_periods = 1.5;
};

struct NodeCounters {
  std::uint64_t syncs = 0;
  std::uint64_t rpdos = 0;
  std::uint64_t sdo_requests = 0;
  std::uint64_t sdo_aborts = 0;
  std::uint64_t malformed = 0;  // frames for this node that failed validation
  std::uint64_t emcys = 0;
};

class DriveNode {
 public:
  DriveNode(std::uint8_t id, const AxisLimits& limits, std::int32_t initial_position);

  // Power on: boot-up message, then Pre-operational.
  void power_on(std::int64_t now_ns, std::vector<Frame>& out);
  // Any frame seen on the bus; the node takes what is addressed to it.
  void on_frame(const Frame& f, std::int64_t now_ns, std::vector<Frame>& out);
  // Time passes: heartbeat producer, fault reaction completion.
  void on_tick(std::int64_t now_ns, std::vector<Frame>& out);
  // Raise a fault with an EMCY code (also what the supervision functions call).
  void raise_fault(std::uint16_t code, std::int64_t now_ns, std::vector<Frame>& out);

  std::uint8_t id() const { return id_; }
  Cia402State state() const { return state_; }
  NmtState nmt() const { return nmt_; }
  std::int32_t position() const { return actual_; }
  std::int32_t target() const { return target_; }
  std::uint16_t statusword() const;
  std::uint16_t last_emcy() const { return last_emcy_; }
  std::uint16_t heartbeat_ms() const { return heartbeat_ms_; }
  std::int8_t mode() const { return mode_; }
  double period_s() const;
  const NodeCounters& counters() const { return counters_; }
  // When on_tick next has something to do (heartbeat), for the caller's sleep.
  std::int64_t next_deadline_ns() const;

 private:
  void handle_nmt(const Frame& f, std::int64_t now, std::vector<Frame>& out);
  void handle_sdo(const Frame& f, std::int64_t now, std::vector<Frame>& out);
  void handle_rpdo(const Frame& f);
  void handle_sync(std::int64_t now, std::vector<Frame>& out);
  void apply_command(std::uint16_t cw, std::int64_t now, std::vector<Frame>& out);
  void move(std::int64_t now, std::vector<Frame>& out);
  std::uint32_t sdo_read(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                         std::uint8_t& size) const;
  std::uint32_t sdo_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                          std::uint8_t size, std::int64_t now, std::vector<Frame>& out);
  void reset_communication(std::int64_t now, std::vector<Frame>& out);
  void reset_application();
  void enter(Cia402State s);

  std::uint8_t id_;
  AxisLimits limits_;
  AxisLimits defaults_;
  NmtState nmt_ = NmtState::BootUp;
  Cia402State state_ = Cia402State::NotReadyToSwitchOn;
  // object dictionary values
  std::uint16_t controlword_ = 0;
  std::int8_t mode_ = 0;
  std::uint8_t interp_value_ = 4;
  std::int8_t interp_exponent_ = -3;
  std::uint16_t heartbeat_ms_ = 0;
  std::uint8_t error_register_ = 0;
  std::uint16_t last_emcy_ = 0;
  // RPDO data latched until the next SYNC (synchronous RPDO, transmission type 1)
  bool rpdo_pending_ = false;
  std::uint16_t rpdo_cw_ = 0;
  std::int32_t rpdo_target_ = 0;
  // motion
  double pos_ = 0.0;  // counts, continuous
  double vel_ = 0.0;  // counts/s
  std::int32_t actual_ = 0;
  std::int32_t target_ = 0;
  bool following_error_ = false;
  std::int64_t next_heartbeat_ns_ = 0;
  NodeCounters counters_{};
};

}  // namespace puma_drives
