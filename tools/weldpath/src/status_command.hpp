// `weldpath status`, and the text reports of weldctl's status and of a run's end (which
// `weldpath send` prints too).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "arcsym/firmware/protocol_messages.hpp"

namespace weldpath {

struct StatusArgs {
  std::string to = "127.0.0.1:5555";
  std::string key;   ///< the intake's key file (weldctl's server.key_file); empty: none
  std::string cell;  ///< a cell file that must be the one weldctl runs; empty: none checked
};

void add_status_command(CLI::App& app, StatusArgs& args);
int run_status(const StatusArgs& args);

void print_status(const std::string& peer, const arcsym::firmware::protocol::StatusMessage& m);
void print_run_end(const arcsym::firmware::protocol::StatusMessage& m);

}  // namespace weldpath
