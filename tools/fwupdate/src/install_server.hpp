#pragma once
// arcsym-bootctl serve-install: receives one RAUC bundle over TCP and has RAUC install it into
// the inactive slot of the running target's disk (install_protocol.hpp, rauc_install.hpp).
#include <string>

namespace arcsym::fwupdate {

/// Serves until one install succeeded (exit status 0) or `max_seconds` passed (1); requests
/// that fail or are refused are answered and the server keeps listening.
int serve_install(const std::string& device, const std::string& address, int port, int max_seconds);

}  // namespace arcsym::fwupdate
