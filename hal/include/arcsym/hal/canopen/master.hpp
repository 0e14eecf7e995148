// CanopenMaster: the DriveBus over any FrameTransport (a SocketCAN raw socket on the target,
// the in-process bus in host tests). CiA 301 NMT, SYNC, PDO, expedited SDO client with
// timeouts and retries, heartbeat consumer, EMCY decoding; CiA 402 power state machine.
//
// Bring-up (blocking, bounded by bring_up_timeout_ns; or stepwise with begin/step):
//   1. NMT Reset Node to each drive; wait briefly for its boot-up message,
//   2. per drive, in parallel, one SDO at a time: read 0x1000 (must be a CiA 402 device),
//      write 0x6060 = 8 (CSP), 0x60C2:1/2 (interpolation period = cycle), 0x6065 (following
//      error window, if configured), 0x1017 (producer heartbeat); read back 0x6061 = 8,
//   3. NMT Start; from here RPDO1 per drive then SYNC every cycle, drives answer TPDO1,
//   4. controlword 0x06 -> 0x07 -> 0x0F (fault reset first if a drive is in Fault), always
//      commanding the drive's own actual position so that enabling cannot move the arm.
// Cycle: drain at most max_rx_per_call frames, check heartbeat deadlines, send one RPDO1 per
// drive and one SYNC. On a fault (EMCY, drive Fault, heartbeat loss) every drive is
// quick-stopped in the same cycle when quick_stop_on_fault is set.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "arcsym/hal/bus_load.hpp"
#include "arcsym/hal/canopen/codec.hpp"
#include "arcsym/hal/clock.hpp"
#include "arcsym/hal/drive_bus.hpp"
#include "arcsym/hal/transport.hpp"

namespace arcsym::hal::canopen {

struct MasterConfig {
  std::array<JointEncoder, kAxes> joints = puma560_encoders();
  std::array<std::uint8_t, kAxes> node_ids = {1, 2, 3, 4, 5, 6};
  std::uint8_t axis_mask = 0x3F;  // bit i set: axis i is on this bus
  std::int64_t cycle_ns = 4'000'000;
  std::uint16_t producer_heartbeat_ms = 20;  // written to each drive's 0x1017
  std::uint16_t consumer_heartbeat_ms = 60;  // loss declared after this much silence
  std::int64_t sdo_timeout_ns = 100'000'000;
  std::uint8_t sdo_attempts = 3;
  std::int64_t boot_wait_ns = 200'000'000;  // how long to wait for boot-up after reset
  std::int64_t bring_up_timeout_ns = 5'000'000'000;
  std::int64_t bring_up_poll_ns = 1'000'000;
  std::uint32_t following_error_window = 0;  // counts for 0x6065; 0 = keep the drive's own
  bool quick_stop_on_fault = true;
  std::uint32_t bitrate_bps = 1'000'000;
  BusKind bus_kind = BusKind::Classical;
  std::size_t max_rx_per_call = 64;
};

class CanopenMaster final : public DriveBus {
 public:
  CanopenMaster(FrameTransport& transport, Clock& clock, const MasterConfig& cfg);

  BusStatus bring_up() override;
  BusStatus cycle(const JointVector& targets_rad, CycleFeedback& out) override;
  BusStatus quick_stop() override;
  BusStatus disable() override;
  bool next_fault(FaultEvent& out) override;
  BusCounters counters() const override;

  // Validates the configuration and the bus load; Ok or ConfigError / BusLoadTooHigh.
  BusStatus validate() const;
  // Stepwise bring-up: begin, then step until it returns anything but NotReady.
  BusStatus begin_bring_up();
  BusStatus step_bring_up();

  const BusLoad& bus_load() const { return load_; }
  BusLoadConfig bus_load_config() const;
  const CycleFeedback& feedback() const { return feedback_; }
  // Why bring-up or validation failed, for the operator ("node 3: SDO 0x6060:00 aborted ...").
  const char* failure() const { return failure_; }

 private:
  enum class Mode : std::uint8_t { Idle, BringUp, Running, QuickStop, Disabled };
  enum class Phase : std::uint8_t { Boot, Configure, Enable, Done };

  struct Node {
    std::uint8_t id = 0;
    bool present = false;
    // heartbeat consumer
    bool booted = false;
    bool hb_armed = false;
    bool hb_seen = false;
    std::int64_t last_hb_ns = 0;
    NmtState nmt = NmtState::BootUp;
    bool lost = false;
    // process data
    bool tpdo_seen = false;
    bool fresh = false;
    std::uint16_t statusword = 0;
    std::int32_t actual = 0;
    Cia402State state = Cia402State::Unknown;
    std::uint16_t cw = 0;
    std::int32_t target = 0;
    // faults
    bool fault = false;
    bool emcy_active = false;
    // SDO client: index into the configuration script, one transfer outstanding
    std::uint8_t sdo_step = 0;
    bool sdo_pending = false;
    std::uint8_t sdo_tries = 0;
    std::int64_t sdo_deadline_ns = 0;
    Sdo sdo_request{};
  };

  void drain(std::int64_t now);
  void handle(const Frame& f, std::int64_t now);
  void handle_tpdo(Node& n, const Frame& f);
  void handle_emcy(Node& n, std::size_t axis, const Frame& f, std::int64_t now);
  void handle_heartbeat(Node& n, const Frame& f, std::int64_t now);
  void handle_sdo(Node& n, std::size_t axis, const Frame& f, std::int64_t now);
  void check_heartbeats(std::int64_t now);
  void check_drive_faults(std::int64_t now);
  bool sdo_next(Node& n, std::int64_t now);  // true when the node's script is complete
  void send_process_data(const JointVector* targets);
  void send(const Frame& f);
  void push_fault(const FaultEvent& e);
  void fill_feedback();
  BusStatus fail(BusStatus s);
  bool any_fault() const;

  FrameTransport& tx_;
  Clock& clock_;
  MasterConfig cfg_;
  BusLoad load_{};
  std::array<Node, kAxes> nodes_{};
  std::array<std::int8_t, kMaxNodeId + 1> axis_of_node_{};
  Mode mode_ = Mode::Idle;
  Phase phase_ = Phase::Boot;
  std::int64_t phase_start_ns_ = 0;
  std::int64_t deadline_ns_ = 0;
  std::int64_t next_sync_ns_ = 0;
  bool transport_failed_ = false;
  BusCounters counters_{};
  TransportCounters tx_base_{};
  CycleFeedback feedback_{};

  static constexpr std::size_t kFaultQueue = 32;
  std::array<FaultEvent, kFaultQueue> faults_{};
  std::size_t fault_head_ = 0;
  std::size_t fault_count_ = 0;

  mutable char failure_[320] = {};  // written by validate() too
};

// The 0x60C2 encoding of a period: value (u8) * 10^exponent s, exponent in [-6, -3] chosen
// as the coarsest that represents the period exactly. False if none does.
bool interpolation_period(std::int64_t period_ns, std::uint8_t& value, std::int8_t& exponent);

}  // namespace arcsym::hal::canopen
