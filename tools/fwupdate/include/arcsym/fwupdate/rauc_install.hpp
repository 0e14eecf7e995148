#pragma once
// The project's part of an install by RAUC on the target. RAUC verifies the bundle (CMS under
// the update CA), writes the slot and switches GRUB's block; around that, its handlers
// (firmware/target/rauc/system.conf) run `arcsym-bootctl rauc-handler STAGE`:
//
//   pre-install   the bundle is verified and mounted, nothing written. The slot image inside
//                 must carry the seal the booted system will check (its Ed25519 signature
//                 under the disk's keyring, every part); its target and version must agree
//                 with RAUC's manifest (the mounted bundle's manifest.raucm); the disk's policy
//                 must allow it (target, size, no downgrade below the good slot unless forced).
//                 Only then the record marks the slot `writing`. Any refusal leaves slot, record
//                 and GRUB's block untouched.
//   post-install  RAUC has written the slot and put it first in GRUB's order: read the slot
//                 back past the page cache, compare with the image, and put it on trial.
//
// The install service (serve-install) passes the host's options (tries, force) in a file and
// learns from another whether the pre-install checks passed: a failed install before that
// point was refused with nothing written.

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace arcsym::fwupdate {

/// Where the install service and the handlers meet (the target's /run is RAM).
inline constexpr const char* kInstallOptionsFile = "/run/arcsym/install.options";
inline constexpr const char* kInstallStartedFile = "/run/arcsym/install.started";
inline constexpr const char* kInstallRefusalFile = "/run/arcsym/install.refusal";

/// What the host asked for with the bundle.
struct InstallOptions {
  int tries = 3;
  bool force = false;
};

/// "tries N\nforce 0|1\n" and back; parse gives the defaults for what is missing or malformed.
std::string format_install_options(const InstallOptions& o);
InstallOptions parse_install_options(std::string_view text);

/// What RAUC's manifest (manifest.raucm, an INI file) says in its [update] section.
struct RaucUpdate {
  std::string compatible;
  std::string version;
};

/// The [update] section's compatible and version ("" for what is missing).
RaucUpdate parse_rauc_manifest(std::string_view text);

/// Looks a variable of RAUC's handler environment up (std::getenv in the target).
using EnvLookup = std::function<const char*(const char*)>;

/// The slot RAUC installs into (0 = A, 1 = B): the first of RAUC_TARGET_SLOTS, by its
/// RAUC_SLOT_BOOTNAME_<n>. nullopt and `why` when the environment does not name one.
std::optional<int> rauc_target_slot(const EnvLookup& env, std::string* why);

/// Runs handler `stage` ("pre-install" or "post-install") on disk `device`, reading RAUC's
/// environment through `env`. Exit status: 0 go on, 3 refused, 4 I/O error; the reason is
/// printed and, for a refusal, written to kInstallRefusalFile.
int rauc_handler(const std::string& device, std::string_view stage, const EnvLookup& env);

}  // namespace arcsym::fwupdate
