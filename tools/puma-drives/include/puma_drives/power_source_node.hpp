// The emulated welding power source: a CiA 401 style I/O node with the process data of
// arcsym/hal/canopen/power_source.hpp (RPDO1 digital outputs + wire-feed set point, TPDO1
// digital inputs + welding current, both transmission type 1), an SDO server on its own object
// dictionary (power-source.eds beside this tool describes it), NMT slave, heartbeat producer
// (0x1017) and consumer of the master's heartbeat (0x1016:1), EMCY producer. Pure logic like
// DriveNode: frames in, frames out, time passed in by the caller.
//
// Arc physics are arcsym::hal::sim::SimPowerSource's, the model the in-process simulated bus
// runs too, so that the controller meets the same source on either bus: the arc strikes
// `ignition_ms` after the trigger (arc on) is applied with the gas valve open and a wire-feed
// set point above 0, while the node is Operational and its master heard; it burns with
// 30 A + 20 A per m/min of wire feed and goes out at once when any of that ends. The model runs
// at every SYNC (after the latched RPDO1 took effect) and whenever an output, the NMT state or an
// injected fault changes.
//
// Safe state: on the loss of the master's heartbeat, on leaving Operational (NMT Stop, Enter
// Pre-operational) and on a reset every output is switched off (gas closed, trigger off, wire
// feed 0) and a latched RPDO is discarded.
#pragma once

#include <cstdint>
#include <vector>

#include "arcsym/hal/canopen/power_source.hpp"
#include "arcsym/hal/sim/sim_power_source.hpp"
#include "puma_drives/node_services.hpp"
#include "puma_drives/object_dictionary.hpp"

namespace puma_drives {

// The emulated power source's identity (0x1018) and name (0x1008).
inline constexpr std::uint32_t kPowerSourceVendorId = 0x00000A5C;  // the emulator's, as the drives'
inline constexpr std::uint32_t kPowerSourceProductCode = 0x00000401;  // CiA 401 power source
inline constexpr std::uint32_t kPowerSourceRevision = 0x00010000;
inline constexpr const char* kPowerSourceName = "arcsym power source";

// The one transmission type both process-data objects accept: synchronous, every SYNC.
inline constexpr std::uint8_t kPowerSourceTransmissionType = 1;

struct PowerSourceConfig {
  std::uint8_t node_id = 0;         // 0: no power source is emulated
  std::uint32_t ignition_ms = 120;  // trigger to established arc
};

/// Highest ignition delay the emulator accepts [ms].
inline constexpr std::uint32_t kMaxIgnitionMs = 10'000;

/// The dictionary of the power source at node `id` as it leaves the factory.
ObjectDictionary make_power_source_dictionary(std::uint8_t id);

class PowerSourceNode final : private SdoHooks {
 public:
  explicit PowerSourceNode(const PowerSourceConfig& cfg);

  // Power on: boot-up message, then Pre-operational.
  void power_on(std::int64_t now_ns, std::vector<Frame>& out);
  // Any frame seen on the bus; the node takes what is addressed to it.
  void on_frame(const Frame& f, std::int64_t now_ns, std::vector<Frame>& out);
  // Time passes: heartbeat producer and consumer.
  void on_tick(std::int64_t now_ns, std::vector<Frame>& out);
  // When on_tick next has something to do (heartbeats), for the caller's sleep.
  std::int64_t next_deadline_ns() const;

  // Fault injection (DriveSet::command's `arc ...`).
  // The arc strikes no more (a burning one goes out) until clear_injection().
  void inject_no_ignite(std::int64_t now_ns);
  // The burning arc goes out now and strikes again only once the trigger has been released and
  // applied again. False when no arc burns.
  bool lose_arc(std::int64_t now_ns);
  // A fault of the source: fault bit, EMCY `code` (not 0), the arc out and none struck until
  // clear_injection().
  void inject_fault(std::uint16_t code, std::int64_t now_ns, std::vector<Frame>& out);
  // Ends no-ignite, an injected fault, a lost arc's wait for the trigger and a lost master's
  // heartbeat fault; EMCY 0x0000 when a fault was active.
  void clear_injection(std::int64_t now_ns, std::vector<Frame>& out);

  std::uint8_t id() const { return id_; }
  NmtState nmt() const { return nmt_; }
  std::uint32_t ignition_ms() const { return ignition_ms_; }
  // The outputs in force (0x6200:01, 0x6411:01).
  std::uint8_t outputs() const;
  std::int16_t wire_feed() const;  // [0.01 m/min]
  // The inputs the next TPDO1 carries (0x6000:01, 0x6401:01), as of the model's last step.
  std::uint8_t inputs() const;
  std::int16_t current_a() const { return in_.current_a; }
  bool established() const { return arc_.established(); }
  bool fault() const { return arc_.faulted() || heartbeat_lost_; }
  bool no_ignite() const { return arc_.no_ignition(); }
  std::uint16_t fault_code() const { return fault_code_; }  // of the injected fault; 0: none
  bool heartbeat_lost() const { return heartbeat_lost_; }
  std::uint16_t last_emcy() const { return last_emcy_; }
  std::uint16_t heartbeat_ms() const { return static_cast<std::uint16_t>(od_.get(0x1017, 0)); }
  const NodeCounters& counters() const { return counters_; }
  const ObjectDictionary& od() const { return od_; }

 private:
  std::uint32_t sdo_write(OdEntry& e, std::uint32_t value, std::int64_t number, std::int64_t now_ns,
                          std::vector<Frame>& out) override;
  void sdo_before_upload() override { publish(); }

  void handle_nmt(const Frame& f, std::int64_t now, std::vector<Frame>& out);
  void handle_rpdo(const Frame& f);
  void handle_sync(std::int64_t now, std::vector<Frame>& out);
  void set_outputs(std::uint8_t digital, std::int16_t wire_feed, std::int64_t now);
  void outputs_off(std::int64_t now);
  // One step of the arc model at `now` with the outputs in force.
  void step_arc(std::int64_t now);
  void send_emcy(std::uint16_t code, std::vector<Frame>& out);
  void reset_communication(std::int64_t now, std::vector<Frame>& out);
  void reset_application(std::int64_t now);
  void publish();  // live values (inputs, current, error register) into the dictionary
  std::uint8_t error_register() const;

  std::uint8_t id_;
  std::uint32_t ignition_ms_;
  ObjectDictionary od_;
  NmtState nmt_ = NmtState::BootUp;
  SdoServer sdo_;
  Heartbeat hb_;
  arcsym::hal::sim::SimPowerSource arc_;
  arcsym::hal::canopen::PowerSourceInputs in_{};  // the model's last answer
  std::uint16_t fault_code_ = 0;
  bool heartbeat_lost_ = false;
  std::uint16_t last_emcy_ = 0;
  // RPDO1 is latched and applied at the next SYNC (transmission type 1).
  bool rpdo_pending_ = false;
  arcsym::hal::canopen::PowerSourceOutputs rpdo_{};
  NodeCounters counters_{};
};

}  // namespace puma_drives
