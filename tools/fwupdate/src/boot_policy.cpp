#include "arcsym/fwupdate/boot_policy.hpp"

namespace arcsym::fwupdate {

namespace {

SlotInfo& at(BootRecord& r, int slot) {
  return r.slot[static_cast<std::size_t>(slot)];
}

bool valid_slot(int slot) {
  return slot >= 0 && slot < kSlots;
}

}  // namespace

bool mark_good(BootRecord& r, int slot, std::string* why) {
  if (!valid_slot(slot) || slot != r.booted_slot) {
    if (why)
      *why = std::string("slot ") + slot_name(slot) + " is not the booted slot (" +
             slot_name(r.booted_slot) + ")";
    return false;
  }
  SlotInfo& s = at(r, slot);
  if (s.state != SlotState::installed && s.state != SlotState::good) {
    if (why) *why = std::string("slot ") + slot_name(slot) + " is " + to_string(s.state);
    return false;
  }
  s.state = SlotState::good;
  s.tries_left = 0;
  s.reason = "";
  r.good_slot = slot;
  if (r.try_slot == slot) r.try_slot = -1;
  return true;
}

bool mark_bad(BootRecord& r, int slot, std::string_view reason, std::string* why) {
  if (!valid_slot(slot) || slot != r.booted_slot) {
    if (why)
      *why = std::string("slot ") + slot_name(slot) + " is not the booted slot (" +
             slot_name(r.booted_slot) + ")";
    return false;
  }
  SlotInfo& s = at(r, slot);
  const std::string text = clean_reason(reason);
  if (slot == r.good_slot) {
    s.reason = "health check failed on the good slot: " + text;
    return true;
  }
  s.state = SlotState::bad;
  s.tries_left = 0;
  s.reason = "health check failed: " + text;
  if (r.try_slot == slot) r.try_slot = -1;
  return true;
}

int inactive_slot(const BootRecord& r) {
  return r.good_slot == 0 ? 1 : 0;
}

}  // namespace arcsym::fwupdate
