// The object dictionary of one emulated drive: a table of entries (index, sub-index, data
// type, access, PDO mappability, value, default, value range) that the SDO server reads and
// writes and that the node's behaviour reads its parameters from. Types and access follow
// CiA 301 / CiA 306 (the EDS puma-drive.eds beside this tool describes the same table).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace puma_drives {

// CiA 301 Table 44 data type codes (the EDS DataType values).
enum class DataType : std::uint16_t {
  Boolean = 0x0001,
  Integer8 = 0x0002,
  Integer16 = 0x0003,
  Integer32 = 0x0004,
  Unsigned8 = 0x0005,
  Unsigned16 = 0x0006,
  Unsigned32 = 0x0007,
  VisibleString = 0x0009,
};

enum class Access : std::uint8_t { ReadOnly, WriteOnly, ReadWrite, Const };

// CiA 306 ObjectType codes.
enum class ObjectCode : std::uint8_t { Var = 0x7, Array = 0x8, Record = 0x9 };

/// Bytes of a numeric type; 0 for a string.
std::uint8_t type_size(DataType t);
bool type_signed(DataType t);
/// The EDS spelling: "ro", "wo", "rw", "const".
const char* access_name(Access a);
inline bool readable(Access a) {
  return a != Access::WriteOnly;
}
inline bool writable(Access a) {
  return a == Access::WriteOnly || a == Access::ReadWrite;
}

struct OdEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  DataType type = DataType::Unsigned32;
  Access access = Access::ReadOnly;
  bool pdo_mappable = false;
  std::uint32_t value = 0;          // raw bits, the low type_size() bytes
  std::uint32_t default_value = 0;  // what a reset restores
  bool limited = false;             // writes outside [low, high] abort with 0x06090030
  std::int64_t low = 0;
  std::int64_t high = 0;
  std::string name;
  std::string text;  // the value of a VISIBLE_STRING (read-only here)
};

struct OdObject {
  std::uint16_t index = 0;
  ObjectCode code = ObjectCode::Var;
  std::string name;
};

/// The value of an entry as a number, sign-extended for the signed types.
std::int64_t numeric(const OdEntry& e);
/// The raw bits of a number in an entry's type (truncated to its size).
std::uint32_t raw(DataType t, std::int64_t v);

class ObjectDictionary {
 public:
  void add_object(std::uint16_t index, ObjectCode code, std::string name);
  OdEntry& add(OdEntry e);

  OdEntry* find(std::uint16_t index, std::uint8_t subindex);
  const OdEntry* find(std::uint16_t index, std::uint8_t subindex) const;
  const OdObject* object(std::uint16_t index) const;

  /// The device's own access, no checks: 0 for an entry that does not exist.
  std::uint32_t get(std::uint16_t index, std::uint8_t subindex) const;
  std::int64_t get_signed(std::uint16_t index, std::uint8_t subindex) const;
  void set(std::uint16_t index, std::uint8_t subindex, std::uint32_t value);

  /// Restores the defaults of every entry with from <= index <= to (an NMT reset).
  void reset(std::uint16_t from, std::uint16_t to);

  const std::vector<OdEntry>& entries() const { return entries_; }
  const std::vector<OdObject>& objects() const { return objects_; }

 private:
  std::vector<OdEntry> entries_;  // sorted by (index, sub-index)
  std::vector<OdObject> objects_;
};

// The few moves every node's dictionary is written with: an entry, a VAR object with its one
// entry, a value range.
struct OdBuilder {
  ObjectDictionary& od;
  OdEntry& entry(std::uint16_t index, std::uint8_t sub, const char* name, DataType type,
                 Access access, std::uint32_t def, bool mappable = false) {
    OdEntry e;
    e.index = index;
    e.subindex = sub;
    e.type = type;
    e.access = access;
    e.pdo_mappable = mappable;
    e.default_value = def;
    e.name = name;
    return od.add(std::move(e));
  }
  OdEntry& var(std::uint16_t index, const char* name, DataType type, Access access,
               std::uint32_t def, bool mappable = false) {
    od.add_object(index, ObjectCode::Var, name);
    return entry(index, 0, name, type, access, def, mappable);
  }
  static void limit(OdEntry& e, std::int64_t low, std::int64_t high) {
    e.limited = true;
    e.low = low;
    e.high = high;
  }
};

}  // namespace puma_drives
