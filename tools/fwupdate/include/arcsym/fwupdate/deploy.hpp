#pragma once
// The host side of a flash-style update, as RAUC's `install` or SWUpdate do it, with the target
// disk reached as a file: provision a disk, write a bundle to the inactive slot and put it on
// trial. The boot loader itself is GRUB, on the disk (grub_env.hpp).

#include <cstdint>
#include <string>

#include "arcsym/fwupdate/progress.hpp"
#include "arcsym/fwupdate/result.hpp"

namespace arcsym::fwupdate {

struct DiskOptions {
  std::string out_path;
  std::string pubkey_path;
  std::string compatible;
  std::uint64_t slot_size = 64ull << 20;
  bool force = false;          ///< overwrite an existing file
  std::string initial_bundle;  ///< written to slot A and marked good (factory provisioning)
};

/// Makes a new target disk: keyring, record, two empty slots, optionally a first bundle in A.
Result create_disk(const DiskOptions& o);

struct DeployOptions {
  bool force = false;  ///< allow a downgrade
  int tries = 3;       ///< trial boots before the loader gives the new slot up
  ProgressStyle progress = ProgressStyle::automatic;
};

/// Verifies `bundle_path` (signature against the disk's keyring, every part's hash, target,
/// version, size) before writing anything; then writes the inactive slot, reads it back, and
/// only then switches the record to try it.
Result deploy(const std::string& bundle_path, const std::string& disk_path, const DeployOptions& o);

/// The record in readable form (`raw`: the record's own text).
Result disk_status(const std::string& disk_path, bool raw);

}  // namespace arcsym::fwupdate
