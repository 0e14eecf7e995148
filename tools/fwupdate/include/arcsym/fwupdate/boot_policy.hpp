#pragma once
// What the boot loader and the booted system do to the record: pure functions from one record
// to the next, so the whole A/B protocol is unit-tested without a disk or a boot.
//
//   deploy   : slot X  writing            -> installed, tries N, try = X   (after read-back)
//   loader   : try X with tries > 0       -> tries - 1, booted = X, boot X
//              try X with tries == 0      -> X bad ("boot attempts exhausted"), boot good
//   target   : health check passed on X   -> X good, good = X, try = none
//              health check failed on X   -> X bad (reason), try = none; the next boot is good

#include <string>
#include <string_view>

#include "arcsym/fwupdate/boot_record.hpp"

namespace arcsym::fwupdate {

struct BootChoice {
  int slot = -1;       ///< what to boot (-1: nothing bootable)
  bool trial = false;  ///< a try boot of a slot not yet known good
  int tries_left = 0;  ///< after this boot, for a trial
  std::string note;    ///< what the loader decided and why, for its log
};

/// The loader's step: chooses the slot and updates `r` (decrement, give up, booted, count).
BootChoice choose_boot(BootRecord& r);

/// The booted slot passed its health check. False (and `why`) when `slot` was not booted.
bool mark_good(BootRecord& r, int slot, std::string* why = nullptr);

/// The booted slot failed its health check: give it up, so the next boot takes the good slot.
/// A failing good slot is only annotated: there is nothing better to fall back to.
bool mark_bad(BootRecord& r, int slot, std::string_view reason, std::string* why = nullptr);

/// The loader could not use `slot` (its bundle failed verification): give it up.
void give_up_slot(BootRecord& r, int slot, std::string_view reason);

/// The slot a deploy writes: the one that is not good (A on a disk with no good slot).
int inactive_slot(const BootRecord& r);

}  // namespace arcsym::fwupdate
