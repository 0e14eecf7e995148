/// \file
/// The bring-up sequence: the SDO script that configures one drive, built from MasterConfig and
/// the drive's DriveSetup, and its execution on that drive's SDO client. Per drive, in order:
///
///   read   0x1000        device type: the low 16 bits must be 402 (0x0192)
///   read   0x1018:1..4   identity (vendor, product, revision, serial); vendor and product must
///                        match DriveSetup's when those are non-zero
///   read   0x1008        device name (segmented upload), kept for the operator
///   RPDO1  0x1400:1 = 0x80000000 | COB-ID (disabled), 0x1400:2 = 1, 0x1600:0 = 0,
///          0x1600:1..n = 0xIIIISSLL, 0x1600:0 = n, 0x1400:1 = COB-ID (enabled)
///   TPDO1  the same on 0x1800 / 0x1A00
///   write  0x1017        producer heartbeat [ms]
///   write  0x1016:1      consumer of the master's heartbeat: (master id << 16) | time [ms]
///   write  0x1005 = 0x80 (SYNC COB-ID, consumer), 0x1006 = cycle [us]
///   write  0x6060 = 8    (Cyclic Synchronous Position); read back 0x6061 = 8
///   write  0x60C2:1/2    interpolation period = cycle
///   write  0x607D:1/2    software position limits, when min < max
///   write  0x605A        quick-stop option code
///   write  0x6065        following-error window, when configured
///
/// Transmission type 1 for both PDOs. TPDO1: the drive sends on every SYNC, so the master
/// reads every axis's position from the same instant. RPDO1: synchronous, so each drive
/// applies the controlword and target it received at the next SYNC; all six axes latch their
/// targets together, whatever the order their RPDOs had on the bus (0xFF would apply each on
/// arrival, spreading the axes over the RPDO burst).
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "arcsym/hal/canopen/master_config.hpp"
#include "arcsym/hal/canopen/sdo_client.hpp"

namespace arcsym::hal::canopen {

/// RPDO transmission type written to 0x1400:2: act on every SYNC
inline constexpr std::uint8_t kRpdoTransmissionType = 1;
/// TPDO transmission type written to 0x1800:2: send on every SYNC
inline constexpr std::uint8_t kTpdoTransmissionType = 1;
inline constexpr std::uint32_t kPdoInvalid = 0x80000000u;  ///< COB-ID bit 31: PDO does not exist
/// modes of operation 0x6060 value of Cyclic Synchronous Position
inline constexpr std::uint8_t kModeCsp = 8;
/// device profile number in 0x1000 bits 0..15 of a CiA 402 drive
inline constexpr std::uint16_t kProfileCia402 = 0x0192;

/// What one script step does: an expedited read (checked or recorded), a write, or a read of a
/// string (the device name).
enum class SdoOp : std::uint8_t { Read, Write, ReadString };

/// What a read's value is checked against or recorded as.
enum class SdoCheck : std::uint8_t {
  None,
  DeviceType,
  DeviceType401,
  Vendor,
  Product,
  Revision,
  Serial,
  Name,
  ModeCsp,
};

/// One SDO transfer of the bring-up script.
struct SdoStep {
  SdoOp op = SdoOp::Read;     ///< read, write or string read
  std::uint16_t index = 0;    ///< object index
  std::uint8_t subindex = 0;  ///< object sub-index
  std::uint8_t size = 0;      ///< write: bytes (1, 2, 4)
  std::uint32_t value = 0;    ///< write: the value; read: the expected value when check says so
  SdoCheck check = SdoCheck::None;  ///< what a read is checked against or recorded as
};

/// The SDO transfers that configure one drive, in order (fixed capacity, no heap).
struct SdoScript {
  static constexpr std::size_t kMaxSteps = 48;  ///< 44 with two full 8-entry mappings
  std::array<SdoStep, kMaxSteps> steps{};       ///< the steps; only the first count are used
  std::uint8_t count = 0;                       ///< steps in the script
};

/// The 0x60C2 encoding of a period: value (u8) * 10^exponent s, exponent in [-6, -3] chosen
/// as the coarsest that represents the period exactly. False if none does.
bool interpolation_period(std::int64_t period_ns, std::uint8_t& value, std::int8_t& exponent);

/// The script for one axis. False when the configuration cannot be scripted (a mapping of
/// more than eight entries, a cycle 0x60C2 cannot express); validate the config first.
bool build_bring_up_script(const MasterConfig& cfg, std::size_t axis, SdoScript& out);

/// The script for the welding power source (power_source.hpp): device type (profile 401),
/// identity and name as a drive's, both PDOs synchronous (transmission type 1; the mapping is
/// the device's own), its heartbeat, its consumer of the master's heartbeat, SYNC and cycle.
/// False without a power source in cfg.
bool build_power_source_script(const MasterConfig& cfg, SdoScript& out);
/// "upload 0x1018:01" / "download 0x1600:01 = 0x60400010".
void describe_step(const SdoStep& s, char* out, std::size_t cap);

/// What bring-up read from a drive: 0x1000, the identity object 0x1018 and the device name 0x1008.
struct DriveIdentity {
  /// longest device name kept (longer names are truncated)
  static constexpr std::size_t kNameCapacity = 63;
  std::uint32_t device_type = 0;      ///< 0x1000 device type
  std::uint32_t vendor_id = 0;        ///< 0x1018:1 vendor id
  std::uint32_t product_code = 0;     ///< 0x1018:2 product code
  std::uint32_t revision = 0;         ///< 0x1018:3 revision number
  std::uint32_t serial = 0;           ///< 0x1018:4 serial number
  char name[kNameCapacity + 1] = {};  ///< 0x1008 device name, NUL-terminated
  bool name_truncated = false;        ///< the device name was longer than kNameCapacity
};

/// One drive's bring-up: walks the script on the drive's SDO client, checks what it reads.
class DriveBringUp {
 public:
  /// Where the bring-up of one drive stands after advance().
  enum class Progress : std::uint8_t {
    Sent,      // a request was written to `out`: send it
    Waiting,   // a transfer is outstanding
    Complete,  // the whole script is done
    Aborted,   // the drive aborted a transfer (why says which, with the code in words)
    TimedOut,  // the drive did not answer
    Refused,   // the drive answered a value the master does not accept
  };

  /// Starts the script of `axis` under `cfg` (builds it; no frame is sent yet).
  void begin(const MasterConfig& cfg, std::size_t axis);
  /// Starts the power source's script under `cfg` (build_power_source_script).
  void begin_power_source(const MasterConfig& cfg);
  /// Moves on after the client finished a transfer and starts the next one.
  Progress advance(SdoClient& sdo, std::int64_t now, Frame& out, char* why, std::size_t cap);

  /// What the drive reported about itself so far.
  const DriveIdentity& identity() const { return identity_; }
  /// The script being walked.
  const SdoScript& script() const { return script_; }
  /// Index of the current step in the script.
  std::uint8_t step() const { return step_; }

 private:
  bool accept(const SdoStep& st, const SdoClient& sdo, char* why, std::size_t cap);

  SdoScript script_{};
  DriveSetup setup_{};
  DriveIdentity identity_{};
  std::uint8_t node_ = 0;
  std::uint8_t step_ = 0;
  bool started_ = false;  // the current step's transfer was started
};

}  // namespace arcsym::hal::canopen
