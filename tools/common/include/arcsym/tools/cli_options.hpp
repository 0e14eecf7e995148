/// \file
/// The command-line values more than one tool takes, read one way (CLI11), and one convention
/// for a refused command line: a line "PROGRAM: error: WHAT (see PROGRAM --help)" on stderr and
/// exit status 2, whichever option it was. Start-up code: it allocates and throws.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace arcsym::tools {

/// The exit status of a refused command line.
inline constexpr int kUsageExit = 2;

/// Parses argv into app. nullopt: go on; otherwise the exit status to return from main (0 after
/// --help, kUsageExit after a refusal, which has been reported on stderr as above). A word where
/// a command takes a subcommand and none of its subcommands is named so is refused as an
/// unknown command ("unknown command 'X' (commands: a, b)"), --help after it or not.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* program);

/// --nodes LIST (parse_node_list: ids and ranges, 1..max_id) into nodes, parsed with the rest of
/// the command line so a bad list is refused like any other bad value; nodes keeps the caller's
/// default when the option is not given.
CLI::Option* add_nodes_option(CLI::App& app, std::vector<std::uint8_t>& nodes, int max_id,
                              const std::string& description);

/// An option NAME taking exactly count comma-separated finite numbers (parse_numbers) into
/// values; values keeps the caller's default when the option is not given.
CLI::Option* add_numbers_option(CLI::App& app, const std::string& name, std::vector<double>& values,
                                std::size_t count, const std::string& description);

}  // namespace arcsym::tools
