// One emulated CiA 402 servo drive as a CANopen node: NMT slave, SDO server (expedited, and
// segmented upload for strings) on a real object dictionary, RPDO1/TPDO1 packed by the
// dictionary's mapping objects, heartbeat producer (0x1017) and consumer (0x1016), EMCY
// producer. Pure logic: frames in, frames out, time passed in by the caller (the socket loop
// reads CLOCK_MONOTONIC; tests pass simulated time). It trusts nothing: every frame is
// validated and malformed ones are ignored and counted, every SDO write is checked against
// the entry's type, access and range and the object's own rules, every target is checked
// before it is used. The SDO server, the heartbeat producer and consumer and the NMT addressing
// are the shared ones of node_services.hpp; the drive's own write rules are its SdoHooks.
//
// What the dictionary decides (the objects the master's bring-up writes):
//   0x1005 which identifier is SYNC; 0x1016:1 whose heartbeat is watched and for how long (a
//   silent master: EMCY 0x8130 and a fault reaction on the quick-stop ramp); 0x1017 the
//   heartbeat period; 0x1400/0x1600 how an RPDO1 is decoded and when it takes effect (types
//   0..240 at the next SYNC, 254/255 on arrival); 0x1800/0x1A00 what TPDO1 carries and how
//   often; 0x6060 the mode (CSP only); 0x60C2 the interpolation period; 0x607D the software
//   position limits (a target outside is refused with EMCY 0x8612); 0x605A the quick-stop
//   reaction (0, 1, 2, 5, 6); 0x6065 the following-error window; 0x6084 / 0x6085 the
//   slow-down and quick-stop decelerations.
#pragma once

#include <cstdint>
#include <vector>

#include "arcsym/hal/canopen/cia402.hpp"
#include "arcsym/hal/canopen/codec.hpp"
#include "arcsym/hal/canopen/drive_setup.hpp"
#include "puma_drives/node_services.hpp"
#include "puma_drives/object_dictionary.hpp"

namespace puma_drives {

using arcsym::hal::canopen::Cia402State;
using arcsym::hal::canopen::DriveSetup;
using arcsym::hal::canopen::Frame;
using arcsym::hal::canopen::NmtState;

// Motion and supervision limits, all on the motor side in encoder counts. The position limits,
// the following-error window and the quick-stop deceleration are the dictionary's defaults
// (0x607D, 0x6065, 0x6085; 0x6084 = max_acceleration) unless the DriveSetup overrides them.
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

// The emulated drive's identity (0x1018) and name (0x1008) when the DriveSetup names none.
inline constexpr std::uint32_t kDeviceType = 0x00020192;   // CiA 402, servo drive
inline constexpr std::uint32_t kVendorId = 0x00000A5C;     // not a registered vendor: an emulator
inline constexpr std::uint32_t kProductCode = 0x00000560;  // Puma 560 joint drive
inline constexpr std::uint32_t kRevision = 0x00010000;
inline constexpr const char* kDeviceName = "arcsym puma-drives CiA 402 joint drive";

/// The dictionary of a drive as it leaves the factory: node id (serial number, PDO COB-IDs),
/// limits (defaults of the motion objects) and the DriveSetup (initial PDO mappings, quick-stop
/// option, and, when non-zero, the limits, window and identity it names).
ObjectDictionary make_drive_dictionary(std::uint8_t id, const AxisLimits& limits,
                                       const DriveSetup& setup);

class DriveNode final : private SdoHooks {
 public:
  DriveNode(std::uint8_t id, const AxisLimits& limits, std::int32_t initial_position,
            const DriveSetup& setup = {});

  // Power on: boot-up message, then Pre-operational.
  void power_on(std::int64_t now_ns, std::vector<Frame>& out);
  // Any frame seen on the bus; the node takes what is addressed to it.
  void on_frame(const Frame& f, std::int64_t now_ns, std::vector<Frame>& out);
  // Time passes: heartbeat producer and consumer, fault reaction.
  void on_tick(std::int64_t now_ns, std::vector<Frame>& out);
  // Raise a fault with an EMCY code (also what the supervision functions call). ramp: the
  // fault reaction brakes on the quick-stop ramp (0x6085) instead of at once.
  void raise_fault(std::uint16_t code, std::int64_t now_ns, std::vector<Frame>& out,
                   bool ramp = false);

  std::uint8_t id() const { return id_; }
  Cia402State state() const { return state_; }
  NmtState nmt() const { return nmt_; }
  std::int32_t position() const { return actual_; }
  std::int32_t target() const { return target_; }
  std::uint16_t statusword() const;
  std::uint16_t last_emcy() const { return last_emcy_; }
  std::uint16_t heartbeat_ms() const { return static_cast<std::uint16_t>(od_.get(0x1017, 0)); }
  std::int8_t mode() const { return static_cast<std::int8_t>(od_.get(0x6060, 0)); }
  double period_s() const;
  const NodeCounters& counters() const { return counters_; }
  const ObjectDictionary& od() const { return od_; }
  // When on_tick next has something to do (heartbeats, fault reaction), for the caller's sleep.
  std::int64_t next_deadline_ns() const;

 private:
  void handle_nmt(const Frame& f, std::int64_t now, std::vector<Frame>& out);
  void handle_rpdo(const Frame& f, std::int64_t now, std::vector<Frame>& out);
  void handle_sync(std::int64_t now, std::vector<Frame>& out);
  bool decode_rpdo(const Frame& f);  // mapped values into the dictionary
  void send_tpdo(std::vector<Frame>& out);
  void apply_command(std::uint16_t cw, std::int64_t now, std::vector<Frame>& out);
  void move(std::int64_t now, std::vector<Frame>& out);
  bool ramp_down(double dt, double deceleration);  // true once stopped
  // The SDO server's hooks: the drive's own write rules, its live values before an upload.
  std::uint32_t sdo_write(OdEntry& e, std::uint32_t value, std::int64_t number, std::int64_t now,
                          std::vector<Frame>& out) override;
  void sdo_before_upload() override { publish(); }
  std::uint32_t check_pdo_comm(const OdEntry& e, std::uint32_t value) const;
  std::uint32_t check_pdo_map(const OdEntry& e, std::uint32_t value) const;
  void reset_communication(std::int64_t now, std::vector<Frame>& out);
  void reset_application();
  void enter(Cia402State s);
  void publish();  // live values (statusword, position, error register) into the dictionary
  std::int16_t quick_stop_option() const;

  std::uint8_t id_;
  AxisLimits limits_;
  ObjectDictionary od_;
  NmtState nmt_ = NmtState::BootUp;
  Cia402State state_ = Cia402State::NotReadyToSwitchOn;
  std::uint16_t controlword_ = 0;  // the previous command, for the fault-reset edge
  std::uint16_t last_emcy_ = 0;
  // RPDO1: a synchronous one is kept until the next SYNC; fresh = one arrived since the last SYNC
  bool rpdo_pending_ = false;
  bool rpdo_fresh_ = false;
  Frame rpdo_frame_{};
  // TPDO1: SYNCs counted toward the transmission type, and the last data sent (types 0/254/255)
  std::uint16_t tpdo_syncs_ = 0;
  Frame tpdo_last_{};
  bool tpdo_sent_ = false;
  SdoServer sdo_;
  Heartbeat hb_;  // producer 0x1017, consumer 0x1016:1
  // motion
  double pos_ = 0.0;  // counts, continuous
  double vel_ = 0.0;  // counts/s
  std::int32_t actual_ = 0;
  std::int32_t target_ = 0;
  bool following_error_ = false;
  bool reaction_ramp_ = false;    // the fault reaction brakes on the quick-stop ramp
  std::int64_t reaction_ns_ = 0;  // when the ramping fault reaction was last advanced
  std::uint8_t error_register_ = 0;
  NodeCounters counters_{};
};

}  // namespace puma_drives
