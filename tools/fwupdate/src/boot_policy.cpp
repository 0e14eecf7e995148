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

BootChoice choose_boot(BootRecord& r) {
  BootChoice c;
  if (valid_slot(r.try_slot) && at(r, r.try_slot).state == SlotState::installed) {
    SlotInfo& t = at(r, r.try_slot);
    if (t.tries_left > 0) {
      --t.tries_left;
      c.slot = r.try_slot;
      c.trial = true;
      c.tries_left = t.tries_left;
      c.note = std::string("trial boot of slot ") + slot_name(r.try_slot) + " (" + t.version +
               "), " + std::to_string(t.tries_left) + " attempt(s) left after this one";
    } else {
      t.state = SlotState::bad;
      t.reason = "boot attempts exhausted: never marked good";
      c.note = std::string("slot ") + slot_name(r.try_slot) + " (" + t.version +
               ") used up its boot attempts without passing its health check; falling back";
      r.try_slot = -1;
    }
  } else if (r.try_slot != -1) {
    r.try_slot = -1;  // a try of a slot that is not installed (written over, given up) is void
  }
  if (c.slot < 0 && !(valid_slot(r.good_slot) && at(r, r.good_slot).state == SlotState::good)) {
    // The good slot was given up (its bundle failed verification): an older good one will do.
    for (int i = 0; i < kSlots; ++i)
      if (at(r, i).state == SlotState::good) r.good_slot = i;
  }
  if (c.slot < 0 && valid_slot(r.good_slot) && at(r, r.good_slot).state == SlotState::good) {
    c.slot = r.good_slot;
    std::string fallback = c.note.empty() ? "" : c.note + "; ";
    c.note = fallback + "booting good slot " + slot_name(r.good_slot) + " (" +
             at(r, r.good_slot).version + ")";
  }
  if (c.slot < 0) {
    c.note += c.note.empty() ? "no bootable slot" : "; no good slot to fall back to";
    return c;
  }
  r.booted_slot = c.slot;
  ++r.boot_count;
  return c;
}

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

void give_up_slot(BootRecord& r, int slot, std::string_view reason) {
  if (!valid_slot(slot)) return;
  SlotInfo& s = at(r, slot);
  s.state = SlotState::bad;
  s.tries_left = 0;
  s.reason = clean_reason(reason);
  if (r.try_slot == slot) r.try_slot = -1;
  if (r.good_slot == slot) r.good_slot = -1;
}

int inactive_slot(const BootRecord& r) {
  return r.good_slot == 0 ? 1 : 0;
}

}  // namespace arcsym::fwupdate
