// weldpath: the host tool: simulate, place, check, send, status, compare, cell, fk, config.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "arcsym/tools/cli_options.hpp"
#include "cell_command.hpp"
#include "check_command.hpp"
#include "compare_command.hpp"
#include "config_command.hpp"
#include "fk_command.hpp"
#include "place_command.hpp"
#include "send_command.hpp"
#include "simulate_command.hpp"
#include "status_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"weldpath: check, simulate and feed arc-welding paths for arcsym"};
  app.require_subcommand(1);
  weldpath::SimulateArgs simulate;
  weldpath::add_simulate_command(app, simulate);
  weldpath::PlaceArgs place;
  weldpath::add_place_command(app, place);
  weldpath::CheckArgs check;
  weldpath::add_check_command(app, check);
  weldpath::SendArgs send;
  weldpath::add_send_command(app, send);
  weldpath::StatusArgs status;
  weldpath::add_status_command(app, status);
  weldpath::CompareArgs compare;
  weldpath::add_compare_command(app, compare);
  weldpath::CellArgs cell;
  weldpath::add_cell_command(app, cell);
  weldpath::FkArgs fk;
  weldpath::add_fk_command(app, fk);
  weldpath::ConfigArgs config;
  weldpath::add_config_command(app, config);
  if (const auto exit = arcsym::tools::parse_command_line(app, argc, argv, "weldpath"))
    return *exit;
  try {
    if (app.got_subcommand("simulate")) return weldpath::run_simulate(simulate);
    if (app.got_subcommand("place")) return weldpath::run_place(place);
    if (app.got_subcommand("check")) return weldpath::run_check(check);
    if (app.got_subcommand("send")) return weldpath::run_send(send);
    if (app.got_subcommand("status")) return weldpath::run_status(status);
    if (app.got_subcommand("compare")) return weldpath::run_compare(compare);
    if (app.got_subcommand("cell")) return weldpath::run_cell(app, cell);
    if (app.got_subcommand("fk")) return weldpath::run_fk(fk);
    if (app.got_subcommand("config")) return weldpath::run_config(config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "weldpath: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
