// tools/puma-drives/puma-drive.eds (CiA 306) against the emulated drive's object dictionary,
// and tools/puma-drives/power-source.eds against the emulated power source's, both ways: every
// object the EDS lists exists in the dictionary with the same object code, data type, access,
// PDO mapping, limits, default and name, and every dictionary object and entry is in the EDS.
// The INI reader here is deliberately small and separate from the emulator's code.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "arcsym/hal/canopen/power_source.hpp"
#include "puma_drives/drive_node.hpp"
#include "puma_drives/power_source_node.hpp"

namespace co = arcsym::hal::canopen;

namespace {

using Section = std::map<std::string, std::string>;  // key (lower case) -> value
using Ini = std::map<std::string, Section>;          // section (lower case) -> keys

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  const auto b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// CiA 306: [section] headers, key=value lines, ';' comments; names are case-insensitive.
Ini read_ini(const std::string& path, std::string& error) {
  Ini ini;
  std::ifstream in(path);
  if (!in) {
    error = "cannot open " + path;
    return ini;
  }
  std::string line, section;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    line = trim(line);
    if (line.empty() || line[0] == ';') continue;
    if (line.front() == '[') {
      if (line.back() != ']') error = "line " + std::to_string(n) + ": bad section header";
      section = lower(trim(line.substr(1, line.size() - 2)));
      if (ini.count(section)) error = "line " + std::to_string(n) + ": duplicate [" + section + "]";
      ini[section];
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || section.empty()) {
      error = "line " + std::to_string(n) + ": not key=value in a section";
      continue;
    }
    const std::string key = lower(trim(line.substr(0, eq)));
    if (ini[section].count(key)) error = "line " + std::to_string(n) + ": duplicate key " + key;
    ini[section][key] = trim(line.substr(eq + 1));
  }
  return ini;
}

// An EDS number: decimal, 0x hex, or $NODEID[+n] (CiA 306 4.6.4).
bool eds_number(std::string s, std::uint8_t node_id, long long& out) {
  long long base = 0;
  s = trim(s);
  if (lower(s).rfind("$nodeid", 0) == 0) {
    base = node_id;
    s = trim(s.substr(7));
    if (s.empty()) {
      out = base;
      return true;
    }
    if (s[0] != '+') return false;
    s = trim(s.substr(1));
  }
  try {
    std::size_t used = 0;
    const long long v = std::stoll(s, &used, 0);
    if (used != s.size()) return false;
    out = base + v;
    return true;
  } catch (...) {
    return false;
  }
}

std::string section_name(const puma_drives::OdEntry& e, puma_drives::ObjectCode code) {
  char b[16];
  if (code == puma_drives::ObjectCode::Var)
    std::snprintf(b, sizeof b, "%04x", e.index);
  else
    std::snprintf(b, sizeof b, "%04xsub%x", e.index, e.subindex);
  return b;
}

constexpr std::uint8_t kNode = 5;

// The checks, for an EDS and the dictionary it describes.
class EdsCheck : public ::testing::Test {
 protected:
  void load(const char* path) {
    ini = read_ini(path, error);
    ASSERT_TRUE(error.empty()) << error;
  }
  // The objects the EDS lists in its three object lists.
  std::set<unsigned> listed() {
    std::set<unsigned> out;
    for (const char* list : {"mandatoryobjects", "optionalobjects", "manufacturerobjects"}) {
      EXPECT_TRUE(ini.count(list)) << list;
      Section& s = ini[list];
      long long n = -1;
      EXPECT_TRUE(eds_number(s["supportedobjects"], kNode, n)) << list;
      EXPECT_EQ(static_cast<std::size_t>(n), s.size() - 1) << list;
      for (long long k = 1; k <= n; ++k) {
        long long index = 0;
        EXPECT_TRUE(eds_number(s[std::to_string(k)], kNode, index)) << list << " " << k;
        EXPECT_TRUE(out.insert(static_cast<unsigned>(index)).second) << "listed twice: " << index;
        // CiA 306: 0x1000, 0x1001, 0x1018 mandatory; 0x2000..0x5FFF manufacturer; others optional.
        const bool mandatory = index == 0x1000 || index == 0x1001 || index == 0x1018;
        const bool manufacturer = index >= 0x2000 && index <= 0x5FFF;
        EXPECT_EQ(std::string(list), mandatory      ? "mandatoryobjects"
                                     : manufacturer ? "manufacturerobjects"
                                                    : "optionalobjects")
            << std::hex << index;
      }
    }
    return out;
  }
  void describes(std::uint32_t vendor, std::uint32_t product, std::uint32_t revision,
                 const char* name) {
    Section& d = ini["deviceinfo"];
    long long v = 0;
    ASSERT_TRUE(eds_number(d["vendornumber"], kNode, v));
    EXPECT_EQ(v, vendor);
    ASSERT_TRUE(eds_number(d["productnumber"], kNode, v));
    EXPECT_EQ(v, product);
    ASSERT_TRUE(eds_number(d["revisionnumber"], kNode, v));
    EXPECT_EQ(v, revision);
    EXPECT_EQ(d["productname"], name);
    EXPECT_EQ(d["nrofrxpdo"], "1");
    EXPECT_EQ(d["nroftxpdo"], "1");
    EXPECT_EQ(ini["fileinfo"]["edsversion"], "4.0");
  }
  void every_eds_object_is_in(const puma_drives::ObjectDictionary& od);
  void every_dictionary_object_is_in_the_eds(const puma_drives::ObjectDictionary& od);
  Ini ini;
  std::string error;
};

class Eds : public EdsCheck {
 protected:
  void SetUp() override { load(ARCSYM_PUMA_EDS); }
  puma_drives::DriveNode drive{kNode, puma_drives::AxisLimits{}, 0, {}};
};

class PowerSourceEds : public EdsCheck {
 protected:
  void SetUp() override { load(ARCSYM_POWER_SOURCE_EDS); }
  puma_drives::PowerSourceNode source{{kNode, 120}};
};

void EdsCheck::every_eds_object_is_in(const puma_drives::ObjectDictionary& od) {
  for (unsigned index : listed()) {
    char name[8];
    std::snprintf(name, sizeof name, "%04x", index);
    SCOPED_TRACE(name);
    ASSERT_TRUE(ini.count(name)) << "no section for a listed object";
    Section& s = ini[name];
    const puma_drives::OdObject* o = od.object(static_cast<std::uint16_t>(index));
    ASSERT_NE(o, nullptr) << "the EDS lists an object the device does not have";
    long long code = 0;
    ASSERT_TRUE(eds_number(s["objecttype"], kNode, code));
    EXPECT_EQ(code, static_cast<long long>(o->code));
    EXPECT_EQ(s["parametername"], o->name);
    std::vector<const puma_drives::OdEntry*> subs;
    for (const auto& e : od.entries())
      if (e.index == index) subs.push_back(&e);
    if (o->code != puma_drives::ObjectCode::Var) {
      long long n = 0;
      ASSERT_TRUE(eds_number(s["subnumber"], kNode, n));
      EXPECT_EQ(static_cast<std::size_t>(n), subs.size());
    }
    for (const puma_drives::OdEntry* e : subs) {
      const std::string sec = section_name(*e, o->code);
      SCOPED_TRACE(sec);
      ASSERT_TRUE(ini.count(sec)) << "a dictionary entry the EDS does not describe";
      Section& v = ini[sec];
      long long t = 0;
      ASSERT_TRUE(eds_number(v["datatype"], kNode, t));
      EXPECT_EQ(t, static_cast<long long>(e->type));
      EXPECT_EQ(lower(v["accesstype"]), puma_drives::access_name(e->access));
      EXPECT_EQ(v["pdomapping"], e->pdo_mappable ? "1" : "0");
      if (o->code != puma_drives::ObjectCode::Var) {
        EXPECT_EQ(v["parametername"], e->name);
      }
      if (e->type == puma_drives::DataType::VisibleString) {
        EXPECT_EQ(v["defaultvalue"], e->text);
      } else {
        long long def = 0;
        ASSERT_TRUE(eds_number(v["defaultvalue"], kNode, def)) << v["defaultvalue"];
        puma_drives::OdEntry probe = *e;
        probe.value = e->default_value;
        EXPECT_EQ(def, puma_drives::numeric(probe));
      }
      EXPECT_EQ(v.count("lowlimit") == 1, e->limited);
      EXPECT_EQ(v.count("highlimit") == 1, e->limited);
      if (e->limited) {
        long long lo = 0, hi = 0;
        ASSERT_TRUE(eds_number(v["lowlimit"], kNode, lo));
        ASSERT_TRUE(eds_number(v["highlimit"], kNode, hi));
        EXPECT_EQ(lo, e->low);
        EXPECT_EQ(hi, e->high);
      }
    }
  }
}

void EdsCheck::every_dictionary_object_is_in_the_eds(const puma_drives::ObjectDictionary& od) {
  const std::set<unsigned> in_eds = listed();
  std::set<std::string> sections;
  for (const puma_drives::OdObject& o : od.objects()) {
    EXPECT_TRUE(in_eds.count(o.index)) << std::hex << o.index << " missing from the EDS lists";
    char b[8];
    std::snprintf(b, sizeof b, "%04x", o.index);
    sections.insert(b);
  }
  for (const auto& e : od.entries()) sections.insert(section_name(e, od.object(e.index)->code));
  // And the EDS has no object sections beyond them (the others are the file's own).
  const std::set<std::string> own = {"fileinfo",           "deviceinfo",       "dummyusage",
                                     "comments",           "mandatoryobjects", "optionalobjects",
                                     "manufacturerobjects"};
  for (const auto& [name, keys] : ini) {
    if (!own.count(name)) {
      EXPECT_TRUE(sections.count(name)) << "[" << name << "] describes nothing";
    }
  }
}

}  // namespace

TEST_F(Eds, DescribesTheDevice) {
  describes(puma_drives::kVendorId, puma_drives::kProductCode, puma_drives::kRevision,
            puma_drives::kDeviceName);
}

TEST_F(Eds, EveryEdsObjectIsInTheDictionaryAlike) {
  every_eds_object_is_in(drive.od());
}

TEST_F(Eds, EveryDictionaryObjectIsInTheEds) {
  every_dictionary_object_is_in_the_eds(drive.od());
}

TEST_F(PowerSourceEds, DescribesTheDevice) {
  describes(puma_drives::kPowerSourceVendorId, puma_drives::kPowerSourceProductCode,
            puma_drives::kPowerSourceRevision, puma_drives::kPowerSourceName);
  EXPECT_EQ(ini["deviceinfo"]["granularity"], "0");  // the mapping cannot be changed
}

TEST_F(PowerSourceEds, EveryEdsObjectIsInTheDictionaryAlike) {
  every_eds_object_is_in(source.od());
}

TEST_F(PowerSourceEds, EveryDictionaryObjectIsInTheEds) {
  every_dictionary_object_is_in_the_eds(source.od());
}

// The fixed mappings the EDS shows are the codec's process data: the objects of
// power_source.hpp, 3 bytes each way.
TEST_F(PowerSourceEds, MappingsAreTheCodecsProcessData) {
  struct Pdo {
    const char* map;
    std::uint16_t first;
    std::uint16_t second;
  };
  for (const Pdo& p : {Pdo{"1600", co::kDigitalOutputs, co::kAnalogOutputs},
                       Pdo{"1a00", co::kDigitalInputs, co::kAnalogInputs}}) {
    SCOPED_TRACE(p.map);
    long long n = 0, a = 0, b = 0;
    ASSERT_TRUE(eds_number(ini[std::string(p.map) + "sub0"]["defaultvalue"], kNode, n));
    ASSERT_TRUE(eds_number(ini[std::string(p.map) + "sub1"]["defaultvalue"], kNode, a));
    ASSERT_TRUE(eds_number(ini[std::string(p.map) + "sub2"]["defaultvalue"], kNode, b));
    EXPECT_EQ(n, 2);
    EXPECT_EQ(a, (static_cast<long long>(p.first) << 16) | 0x0108);   // sub 1, 8 bits
    EXPECT_EQ(b, (static_cast<long long>(p.second) << 16) | 0x0110);  // sub 1, 16 bits
    EXPECT_EQ((a & 0xFF) + (b & 0xFF), co::kPowerSourcePdoBytes * 8);
  }
}
