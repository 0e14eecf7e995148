// The core's cycle as it was before the straight-line LQ and the virtual-joint shortcut in the
// FK (kept here, not in the core, so `arcsym_bench_cycle` can time before and after in one run
// and check that they give the same bits). Only the pieces that changed are copied: the DH
// chain_state, the LQ and the cycle around them; pose_error and the objective are the core's.
#pragma once

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/lq_solver.hpp"

namespace arcsym_before {

arcsym::ChainState chain_state(const arcsym::DhChain& chain, const arcsym::Vec7& theta);
arcsym::LqSolution<7> lq_solve7(const arcsym::Mat6x7& J, const arcsym::Vec6& t, double pivot_floor);
arcsym::RateSolution resolve_augmented(const arcsym::Mat6x7& Jw, const arcsym::Twist& t,
                                       const arcsym::Vec7& theta, const arcsym::LimitObjective& z,
                                       double pivot_floor);
/// control_cycle() for a DH chain and the augmented strategies (what the bench's `arcsym` runs).
arcsym::CycleResult control_cycle(const arcsym::Controller& c, const arcsym::Vec7& theta,
                                  const arcsym::PathSample& desired);

}  // namespace arcsym_before
