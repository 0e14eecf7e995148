#pragma once
// The boot record and GRUB's environment block, kept in step. When the target boots through
// firmware and GRUB (tools/target/bootloader.sh, firmware/target/grub.cfg), GRUB makes the A/B
// choice from its environment block on the EFI system partition, with the variable names of
// RAUC's GRUB backend:
//
//   ORDER     the slots in the order GRUB tries them ("B A": B first)
//   A_OK      1: slot A may be booted; 0: never (empty, being written, or given up)
//   A_TRY     boots of A begun since it was installed or last passed its health check
//   MAX_TRY   boots a slot may begin without a health verdict before GRUB gives it up
//
// GRUB counts A_TRY up before each boot and clears A_OK when the tries are spent; the record
// keeps what GRUB has no room for (versions, hashes, reasons). The functions here are pure:
// what the environment must say for a record, and what a boot GRUB made means for the record.

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "arcsym/fwupdate/boot_record.hpp"

namespace arcsym::fwupdate {

/// The part of GRUB's environment the A/B choice reads and writes.
struct GrubEnv {
  std::string order;                ///< e.g. "B A"
  std::array<int, kSlots> ok{};     ///< A_OK, B_OK
  std::array<int, kSlots> tries{};  ///< A_TRY, B_TRY: boots begun without a verdict
  int max_tries = 3;                ///< MAX_TRY
};

/// Reads `grub-editenv FILE list` output (NAME=VALUE lines). Unknown names are ignored; a
/// known name with a value that is not a small number is an error (nullopt, and `why`).
std::optional<GrubEnv> parse_grub_env(std::string_view listing, std::string* why = nullptr);

/// What the environment must say for record `r`, as NAME=VALUE arguments for `grub-editenv set`
/// (one per line): ORDER (the slot on trial first, then the good slot), A_OK and B_OK (1 for
/// an installed or good slot), MAX_TRY (the trial's tries; 3 without a trial). The try
/// counters are not in it: only a deploy and a passed health check reset one (`reset_try`).
std::string grub_env_lines(const BootRecord& r);

/// "A_TRY=0" for slot 0: the counter line that starts a slot's tries afresh.
std::string reset_try(int slot);

/// GRUB booted `slot`, leaving environment `e`: the record learns it. `slot` becomes the booted
/// one (boot_count + 1); a slot GRUB gave up (installed or on trial in the record, OK=0 in the
/// environment) becomes bad with the reason "boot attempts exhausted". A trial's `tries_left`
/// stays the number granted (it is MAX_TRY): GRUB's counter holds the spent ones. False (and `why`)
/// when `slot` holds nothing bootable by the record.
bool take_grub_boot(BootRecord& r, int slot, const GrubEnv& e, std::string* why = nullptr);

}  // namespace arcsym::fwupdate
