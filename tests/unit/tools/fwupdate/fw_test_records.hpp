#pragma once
// Boot records the fwupdate unit tests start from.
#include <string>

#include "arcsym/fwupdate/boot_record.hpp"

namespace fwtest {

/// A good v1 in A and a freshly deployed v2 in B with `tries` trial boots.
inline arcsym::fwupdate::BootRecord after_deploy(int tries) {
  namespace fw = arcsym::fwupdate;
  fw::BootRecord r;
  r.good_slot = 0;
  r.try_slot = 1;
  // (Whole-struct assignments: member-wise string assignments here trip GCC 12's bogus
  // -Wrestrict at -O3, GCC bug 105329.)
  r.slot[0] = fw::SlotInfo{fw::SlotState::good, std::string("1.0.0"), 0, 0, {}, 0, {}};
  r.slot[1] = fw::SlotInfo{fw::SlotState::installed, std::string("2.0.0"), 0, 0, {}, tries, {}};
  return r;
}

}  // namespace fwtest
