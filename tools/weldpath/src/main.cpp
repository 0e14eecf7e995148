// weldpath: the host tool. Subcommands check, simulate, send, status, place grow with the issues.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "compare_command.hpp"
#include "place_command.hpp"
#include "simulate_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"weldpath: check, simulate and feed arc-welding paths for arcsym"};
  app.require_subcommand(1);
  weldpath::SimulateArgs simulate;
  weldpath::add_simulate_command(app, simulate);
  weldpath::PlaceArgs place;
  weldpath::add_place_command(app, place);
  weldpath::CompareArgs compare;
  weldpath::add_compare_command(app, compare);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "weldpath: error: %s (see weldpath --help)\n", e.what());
    return 2;
  }
  try {
    if (app.got_subcommand("simulate")) return weldpath::run_simulate(simulate);
    if (app.got_subcommand("place")) return weldpath::run_place(place);
    if (app.got_subcommand("compare")) return weldpath::run_compare(compare);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "weldpath: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
