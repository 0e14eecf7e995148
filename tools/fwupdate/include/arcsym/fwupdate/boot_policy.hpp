#pragma once
// What the booted system does to the record: pure functions from one record to the next, so
// the A/B protocol is unit-tested without a disk or a boot. The boot loader's own step (choose,
// count, give up) is GRUB's, on its environment block (grub_env.hpp, firmware/target/grub.cfg).
//
//   deploy   : slot X  writing            -> installed, tries N, try = X   (after read-back)
//   GRUB     : boots X                    -> booted = X; slots it gave up -> bad (take_grub_boot)
//   target   : health check passed on X   -> X good, good = X, try = none
//              health check failed on X   -> X bad (reason), try = none; the next boot is good

#include <string>
#include <string_view>

#include "arcsym/fwupdate/boot_record.hpp"

namespace arcsym::fwupdate {

/// The booted slot passed its health check. False (and `why`) when `slot` was not booted.
bool mark_good(BootRecord& r, int slot, std::string* why = nullptr);

/// The booted slot failed its health check: give it up, so the next boot takes the good slot.
/// A failing good slot is only annotated: there is nothing better to fall back to.
bool mark_bad(BootRecord& r, int slot, std::string_view reason, std::string* why = nullptr);

/// The slot a deploy writes: the one that is not good (A on a disk with no good slot).
int inactive_slot(const BootRecord& r);

}  // namespace arcsym::fwupdate
