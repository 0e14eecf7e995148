#include "fk_command.hpp"

#include <cstdio>

#include "arcsym/kinematics/angles.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "cell_option.hpp"
#include "cli_values.hpp"

namespace weldpath {

void add_fk_command(CLI::App& app, FkArgs& a) {
  CLI::App* s = app.add_subcommand(
      "fk", "forward kinematics of a cell: the tool frame (or --flange) in the base frame, JSON");
  add_cell_option(s, a.cell);
  s->add_option("--theta", a.theta, "the six robot joint values t1,...,t6 [rad, or --deg]")
      ->required();
  s->add_flag("--deg", a.degrees, "--theta is in degrees");
  s->add_flag("--flange", a.flange, "the flange frame (URDF tip_link, last DH row), no torch");
}

int run_fk(const FkArgs& a) {
  const arcsym::cell::Cell cell = load_cell(a.cell);
  arcsym::Vec6 q = parse_vec6(a.theta, "--theta");
  if (a.degrees) q *= arcsym::kRadPerDeg;
  arcsym::Pose T;
  if (a.flange) {
    T = arcsym::flange_frame(cell.model.chain, cell.model.tool, q);
  } else {
    arcsym::Vec7 th;
    th.head<6>() = q;
    th(6) = 0.0;
    T = arcsym::forward_kinematics(cell.model.chain, th);
  }
  std::printf("{\"p\": [%.17g, %.17g, %.17g], \"R\": [", T.p.x(), T.p.y(), T.p.z());
  for (int i = 0; i < 3; ++i)
    std::printf("%s[%.17g, %.17g, %.17g]", i ? ", " : "", T.R(i, 0), T.R(i, 1), T.R(i, 2));
  std::printf("]}\n");
  return 0;
}

}  // namespace weldpath
