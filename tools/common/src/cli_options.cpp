#include "arcsym/tools/cli_options.hpp"

#include <cstdio>
#include <stdexcept>

#include "arcsym/tools/node_list.hpp"
#include "arcsym/tools/number_list.hpp"

namespace arcsym::tools {

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see %s --help)\n", program, e.what(), program);
    return kUsageExit;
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
