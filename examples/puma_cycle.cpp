// An integrator's own control loop around the arcsym core: the paper's Puma 560 with its torch,
// the pipe-bride weld placed in front of it, one second of 4 ms cycles of arcsym::control_cycle
// with the mid-joint strategy. Exit 0 when the tip followed the path (within 1 um) and every
// cycle was well conditioned; the last line says how it went.
#include <cstdio>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/path_sample.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "arcsym/kinematics/robot_model.hpp"

int main() {
  arcsym::ControllerConfig config;  // the Puma of Table 1, theta_bar = theta_R, 4 ms cycles
  config.strategy = arcsym::Strategy::mid;
  const arcsym::Controller controller = arcsym::make_controller(config);

  // The part (the pipe-bride's frame) in the robot's base frame: as `weldpath place` found it.
  arcsym::Pose part;
  part.p = arcsym::Vec3(0.356592, 0.0620453, 0.151352);
  part.R = arcsym::rotation_from_vector(arcsym::Vec3(0.0, 0.0, 0.282006));
  const arcsym::PipeBride weld;  // radius 0.1 m, one turn in 280 s

  // Start on the path: IK from the Puma's home pose to the first sample's frame.
  arcsym::Vec7 seed = arcsym::Vec7::Zero();
  seed.head<6>() << 1.5707963267948966, -1.0471975511965976, 3.141592653589793, 0.0,
      1.0471975511965976, 0.0;
  const arcsym::PathSample first =
      arcsym::to_base_frame(part, arcsym::pipe_bride_sample(weld, 0.0));
  const arcsym::IkResult start = arcsym::solve_initial_configuration(controller, first.pose, seed);
  if (!start.converged) {
    std::printf("puma_cycle: the start pose is out of reach (%.3g m)\n", start.position_error);
    return 1;
  }

  arcsym::Vec7 theta = start.theta;
  double worst_tip_error = 0.0;
  int bad_cycles = 0;
  const int cycles = 250;
  for (int k = 0; k < cycles; ++k) {
    const double t = k * config.dt;
    const arcsym::PathSample desired =
        arcsym::to_base_frame(part, arcsym::pipe_bride_sample(weld, t));
    const arcsym::CycleResult r = arcsym::control_cycle(controller, theta, desired);
    worst_tip_error = r.position_error > worst_tip_error ? r.position_error : worst_tip_error;
    bad_cycles += r.status != arcsym::CycleStatus::ok;
    theta = r.theta_next;  // the caller owns the state, the virtual joint theta(6) included
  }
  const arcsym::Vec6 margins = arcsym::limit_margins(config.model.limits, theta.head<6>());
  const bool ok = worst_tip_error < 1e-6 && bad_cycles == 0 && margins.minCoeff() > 0.0;
  std::printf(
      "puma_cycle: %d cycles of control_cycle, worst tip error %.2e m, "
      "%d ill-conditioned cycles, min limit margin %.3f rad: %s\n",
      cycles, worst_tip_error, bad_cycles, margins.minCoeff(), ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
