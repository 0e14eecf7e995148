#include "arcsym/fwupdate/grub_env.hpp"

#include <charconv>

namespace arcsym::fwupdate {

namespace {

bool bootable(const SlotInfo& s) {
  return s.state == SlotState::installed || s.state == SlotState::good;
}

/// A counter GRUB's script can hold: 0..99 (its if-chain counts to 9).
bool small_number(std::string_view v, int& out) {
  if (v.empty() || v.size() > 2) return false;
  for (const char c : v)
    if (c < '0' || c > '9') return false;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  return ec == std::errc{} && end == v.data() + v.size();
}

}  // namespace

std::optional<GrubEnv> parse_grub_env(std::string_view listing, std::string* why) {
  GrubEnv e;
  while (!listing.empty()) {
    const auto nl = listing.find('\n');
    std::string_view line = listing.substr(0, nl);
    listing = nl == std::string_view::npos ? std::string_view{} : listing.substr(nl + 1);
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) continue;
    const std::string_view name = line.substr(0, eq), value = line.substr(eq + 1);
    int* target = nullptr;
    if (name == "ORDER") {
      e.order = std::string(value);
      continue;
    }
    if (name == "A_OK") target = &e.ok[0];
    if (name == "B_OK") target = &e.ok[1];
    if (name == "A_TRY") target = &e.tries[0];
    if (name == "B_TRY") target = &e.tries[1];
    if (name == "MAX_TRY") target = &e.max_tries;
    if (!target) continue;
    if (!small_number(value, *target)) {
      if (why)
        *why = "GRUB environment: " + std::string(name) + "='" + std::string(value) +
               "' is not a count of boots";
      return std::nullopt;
    }
  }
  return e;
}

std::string grub_env_lines(const BootRecord& r) {
  std::string order;
  auto add = [&](int slot) {
    if (slot < 0 || slot >= kSlots || order.find(slot_name(slot)) != std::string::npos) return;
    if (!order.empty()) order += ' ';
    order += slot_name(slot);
  };
  add(r.try_slot);
  add(r.good_slot);
  for (int i = 0; i < kSlots; ++i) add(i);
  int max_tries = 3;
  if (r.try_slot >= 0 && r.try_slot < kSlots) {
    const SlotInfo& t = r.slot[static_cast<std::size_t>(r.try_slot)];
    if (t.state == SlotState::installed && t.tries_left > 0) max_tries = t.tries_left;
  }
  std::string out = "ORDER=" + order + "\n";
  for (int i = 0; i < kSlots; ++i)
    out += std::string(slot_name(i)) +
           "_OK=" + (bootable(r.slot[static_cast<std::size_t>(i)]) ? "1" : "0") + "\n";
  out += "MAX_TRY=" + std::to_string(max_tries) + "\n";
  return out;
}

std::string reset_try(int slot) {
  return std::string(slot_name(slot)) + "_TRY=0";
}

bool take_grub_boot(BootRecord& r, int slot, const GrubEnv& e, std::string* why) {
  if (slot < 0 || slot >= kSlots || !bootable(r.slot[static_cast<std::size_t>(slot)])) {
    if (why)
      *why = std::string("GRUB booted slot ") + slot_name(slot) + ", which the record holds " +
             (slot < 0 || slot >= kSlots
                  ? "no such slot"
                  : std::string("as ") + to_string(r.slot[static_cast<std::size_t>(slot)].state));
    return false;
  }
  for (int i = 0; i < kSlots; ++i) {
    SlotInfo& s = r.slot[static_cast<std::size_t>(i)];
    const auto n = static_cast<std::size_t>(i);
    if (i != slot && s.state == SlotState::installed && e.ok[n] == 0) {
      s.state = SlotState::bad;
      s.tries_left = 0;
      s.reason = "boot attempts exhausted: " + std::to_string(e.tries[n]) +
                 " boot(s) without a health verdict";
      if (r.try_slot == i) r.try_slot = -1;
    }
  }
  r.booted_slot = slot;
  ++r.boot_count;
  return true;
}

}  // namespace arcsym::fwupdate
