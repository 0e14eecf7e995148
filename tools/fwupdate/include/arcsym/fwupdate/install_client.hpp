#pragma once
// The host side of an install on a running target (install_protocol.hpp).
#include <string>

#include "arcsym/fwupdate/deploy.hpp"

namespace arcsym::fwupdate {

/// Sends RAUC bundle `bundle_path` to the target at `host_port` ("127.0.0.1:5556"), where RAUC
/// installs it into the inactive slot; RAUC's messages are printed as they come. Refused
/// (nothing written on the target) when RAUC or the project's handler refuse the bundle.
Result deploy_remote(const std::string& bundle_path, const std::string& host_port,
                     const DeployOptions& o);

/// The running target's boot record, as text (the STATUS request).
Result remote_status(const std::string& host_port);

}  // namespace arcsym::fwupdate
