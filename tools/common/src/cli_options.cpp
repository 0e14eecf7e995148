#include "arcsym/tools/cli_options.hpp"

#include <cstdio>
#include <stdexcept>

#include "arcsym/tools/node_list.hpp"
#include "arcsym/tools/number_list.hpp"

namespace arcsym::tools {

namespace {

/// "unknown command 'X' (commands: a, b)" when a word was left over by a command that takes
/// subcommands (on the chain of the commands given, from the top): CLI11 keeps it as an extra
/// argument, and --help anywhere would print the help and exit 0 before extras are refused.
std::optional<std::string> unknown_command(const CLI::App& app) {
  for (const CLI::App* at = &app; at != nullptr;) {
    const std::vector<const CLI::App*> subs =
        at->get_subcommands([](const CLI::App*) { return true; });
    if (!subs.empty())
      for (const std::string& word : at->remaining(false)) {
        if (word.empty() || word[0] == '-') continue;
        std::string text = "unknown command '" + word + "'";
        if (at != &app) text += " for '" + at->get_name() + "'";
        text += " (commands:";
        for (std::size_t i = 0; i < subs.size(); ++i)
          text += (i == 0 ? " " : ", ") + subs[i]->get_name();
        return text + ")";
      }
    const std::vector<CLI::App*> given = at->get_subcommands();
    at = given.empty() ? nullptr : given.front();
  }
  return std::nullopt;
}

int refuse(const std::string& what, const char* program) {
  std::fprintf(stderr, "%s: error: %s (see %s --help)\n", program, what.c_str(), program);
  return kUsageExit;
}

}  // namespace

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    if (const auto unknown = unknown_command(app)) return refuse(*unknown, program);
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    if (const auto unknown = unknown_command(app)) return refuse(*unknown, program);
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // "A subcommand is required" for `weldpath nonsense` would hide the word that was wrong.
    if (const auto unknown = unknown_command(app)) return refuse(*unknown, program);
    return refuse(e.what(), program);
  }
  return std::nullopt;
}

CLI::Option* add_nodes_option(CLI::App& app, std::vector<std::uint8_t>& nodes, int max_id,
                              const std::string& description) {
  return app
      .add_option_function<std::string>(
          "--nodes",
          [&nodes, max_id](const std::string& text) {
            try {
              nodes = parse_node_list(text, max_id);
            } catch (const std::invalid_argument& e) {
              throw CLI::ValidationError("--nodes", e.what());
            }
          },
          description)
      ->type_name("LIST");
}

CLI::Option* add_numbers_option(CLI::App& app, const std::string& name, std::vector<double>& values,
                                std::size_t count, const std::string& description) {
  return app
      .add_option_function<std::string>(
          name,
          [&values, count, name](const std::string& text) {
            try {
              values = parse_numbers(text, count, name);
            } catch (const std::invalid_argument& e) {
              throw CLI::ValidationError(e.what());
            }
          },
          description)
      ->type_name("X,Y,...");
}

}  // namespace arcsym::tools
