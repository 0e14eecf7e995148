// The CANopen slave services every emulated node shares (the CiA 402 drives and the CiA 401
// power source): the SDO server on an object dictionary (expedited transfers both ways,
// segmented upload of strings, CiA 301 aborts), the heartbeat producer (0x1017) and consumer
// (0x1016:1), the addressing of NMT commands, and the checks of the communication objects all
// of them carry (0x1005, the PDO COB-IDs). What differs per node, which writes its objects
// accept beyond type, access and range and what a write sets off, stays with the node, behind
// SdoHooks. Pure logic like the nodes: frames in, frames out, time passed in.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "arcsym/hal/canopen/codec.hpp"
#include "puma_drives/object_dictionary.hpp"

namespace puma_drives {

using arcsym::hal::canopen::Frame;
using arcsym::hal::canopen::NmtState;

struct NodeCounters {
  std::uint64_t syncs = 0;
  std::uint64_t rpdos = 0;
  std::uint64_t tpdos = 0;
  std::uint64_t sdo_requests = 0;
  std::uint64_t sdo_aborts = 0;
  std::uint64_t malformed = 0;  // frames for this node that failed validation
  std::uint64_t emcys = 0;
  std::uint64_t heartbeat_events = 0;  // the watched producer fell silent
};

// PDO COB-ID bits (CiA 301 7.5.2.35 / 7.5.2.36).
inline constexpr std::uint32_t kPdoInvalid = 0x80000000u;
inline constexpr std::uint32_t kCobIdExtended = 0x20000000u;
// SYNC COB-ID bit 30: the node generates SYNC.
inline constexpr std::uint32_t kSyncGenerate = 0x40000000u;

/// The error register 0x1001 that goes with an EMCY error code (CiA 301 Table 48): the
/// generic bit and the class of the code's first digit.
std::uint8_t error_register_for(std::uint16_t code);

/// A write of the SYNC COB-ID 0x1005: 0, or the abort code. These nodes consume SYNC (no
/// generator, bit 30) on a non-zero 11-bit identifier.
std::uint32_t check_sync_cob_id(std::uint32_t value);

/// A write of a PDO COB-ID (0x14xx:1 / 0x18xx:1) whose present value is `current`: 0, or the
/// abort code. An 11-bit identifier in the PDO range 0x181..0x57F; bits 0..29 may change only
/// while the PDO does not exist (bit 31 set).
std::uint32_t check_pdo_cob_id(std::uint32_t current, std::uint32_t value);

/// The NMT command of f when it addresses node `self` (its id or 0, all nodes): true and
/// `command` set. A malformed NMT frame is counted.
bool nmt_command_for(const Frame& f, std::uint8_t self, arcsym::hal::canopen::NmtCommand& command,
                     NodeCounters& counters);

/// What a node adds to the SDO server: its own write rules and live values.
class SdoHooks {
 public:
  /// A download that passed the generic checks (the entry is writable, the size is the
  /// type's, the value is within the entry's range): the node's own rules. Stores the value
  /// (e.value = value) and returns 0, or returns an abort code and leaves the entry as it was.
  /// `value` is the raw bits in the entry's type, `number` the same as a number.
  virtual std::uint32_t sdo_write(OdEntry& e, std::uint32_t value, std::int64_t number,
                                  std::int64_t now_ns, std::vector<Frame>& out) = 0;
  /// Before an upload: bring the node's live values into the dictionary.
  virtual void sdo_before_upload() = 0;

 protected:
  ~SdoHooks() = default;
};

/// The SDO server of one node on its dictionary: expedited upload and download, segmented
/// upload of a VISIBLE_STRING longer than four bytes (the device name 0x1008); a segmented
/// download or block transfer is aborted with 0x05040001, a missing object with 0x06020000, a
/// missing sub-index with 0x06090011, a read-only or const entry with 0x06010002, a wrong size
/// with 0x06070010, a value outside the entry's range with 0x06090030.
class SdoServer {
 public:
  /// f arrived on the node's SDO request identifier (0x600 + node).
  void on_request(const Frame& f, std::uint8_t node, ObjectDictionary& od, SdoHooks& hooks,
                  std::int64_t now_ns, std::vector<Frame>& out, NodeCounters& counters);
  /// Reset communication: a transfer in progress ends.
  void reset() { seg_active_ = false; }

 private:
  /// Ends any transfer and answers an abort of index:sub with code (counted).
  void send_abort(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t code,
                  std::vector<Frame>& out, NodeCounters& counters);
  /// An upload segment request: the next segment of the visible string being uploaded.
  void on_upload_segment(const Frame& f, std::uint8_t node, const ObjectDictionary& od,
                         std::vector<Frame>& out, NodeCounters& counters);
  /// An upload (read) of entry e, expedited or, for a string over 4 bytes, segmented.
  void on_upload(const arcsym::hal::canopen::Sdo& q, std::uint8_t node, const OdEntry* e,
                 SdoHooks& hooks, std::vector<Frame>& out, NodeCounters& counters);
  /// A download (write) of q's value to entry e: access, length and range checked, then the
  /// node's hook decides.
  void on_download(const arcsym::hal::canopen::Sdo& q, std::uint8_t node, OdEntry* e,
                   SdoHooks& hooks, std::int64_t now_ns, std::vector<Frame>& out,
                   NodeCounters& counters);

  bool seg_active_ = false;
  bool seg_toggle_ = false;
  std::uint16_t seg_index_ = 0;
  std::uint8_t seg_sub_ = 0;
  std::size_t seg_offset_ = 0;
};

/// Heartbeat producer (period 0x1017 in ms, 0 = off) and consumer of one other node's
/// heartbeat (0x1016:1 = node << 16 | time in ms, time 0 = off). Monitoring starts with the
/// first heartbeat heard from that node (CiA 301 7.2.8.3.2.2); its loss is signalled once, and
/// monitoring restarts with the next heartbeat received.
class Heartbeat {
 public:
  /// Reset communication: the producer is due at once, the consumer stops watching.
  void reset(std::int64_t now_ns);
  /// 0x1017 was written: the next heartbeat is one new period from now.
  void producer_written(std::uint16_t period_ms, std::int64_t now_ns);
  /// 0x1016:1 was written: watching (re)starts with the next heartbeat of the named node.
  void consumer_written() { watching_ = false; }
  /// A frame in the heartbeat range (0x700 + n): when it is the watched node's, it restarts
  /// the consumer's clock; a malformed one is counted.
  void on_frame(const Frame& f, std::uint8_t self, std::uint32_t consumer, std::int64_t now_ns,
                NodeCounters& counters);
  /// Time passes: the heartbeat (NMT state `nmt`) when due; true once when the watched node's
  /// heartbeat has been missing for longer than the consumer time (counted).
  bool on_tick(std::uint8_t self, NmtState nmt, std::uint16_t period_ms, std::uint32_t consumer,
               std::int64_t now_ns, std::vector<Frame>& out, NodeCounters& counters);
  /// When on_tick next has something to do (INT64_MAX: nothing).
  std::int64_t next_deadline_ns(std::uint16_t period_ms, std::uint32_t consumer) const;

 private:
  std::int64_t next_ns_ = 0;
  bool watching_ = false;
  std::int64_t last_heard_ns_ = 0;
};

}  // namespace puma_drives
