#pragma once
// The host side of an install on a running target (install_protocol.hpp).
#include <string>

#include "arcsym/fwupdate/deploy.hpp"

namespace arcsym::fwupdate {

/// Asks the target at `host_port` ("127.0.0.1:5556") for its record and keyring, checks the
/// bundle against them as a deploy to a disk does (nothing is sent when that fails), then
/// streams it; the target writes its inactive slot, reads it back and puts it on trial.
Result deploy_remote(const std::string& bundle_path, const std::string& host_port,
                     const DeployOptions& o);

/// The running target's boot record, as text (the STATUS request).
Result remote_status(const std::string& host_port);

}  // namespace arcsym::fwupdate
