// The core's cycle as it was before the straight-line LQ, the virtual-joint shortcut in the FK
// and the core's own joint sin/cos (kept here, not in the core, so `arcsym_bench_cycle` can time
// before and after in one run). Only the pieces that changed are copied: the DH chain_state, the
// LQ and the cycle around them; pose_error and the objective are the core's.
//
// The joint angles' sin and cos are a parameter: Trig::libm is the code as it ran (std::cos and
// std::sin, timed as before.*), Trig::core takes them from arcsym::joint_sin_cos(), so that the
// agreement check can demand the same bits from the rewrites themselves and compare the trig
// change alone within a tolerance.
#pragma once

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/lq_solver.hpp"

namespace arcsym_before {

enum class Trig { libm, core };

arcsym::ChainState chain_state(const arcsym::DhChain& chain, const arcsym::Vec7& theta,
                               Trig trig = Trig::libm);
arcsym::LqSolution<7> lq_solve7(const arcsym::Mat6x7& J, const arcsym::Vec6& t, double pivot_floor);
arcsym::RateSolution resolve_augmented(const arcsym::Mat6x7& Jw, const arcsym::Twist& t,
                                       const arcsym::Vec7& theta, const arcsym::LimitObjective& z,
                                       double pivot_floor);
/// control_cycle() for a DH chain and the augmented strategies (what the bench's `arcsym` runs).
arcsym::CycleResult control_cycle(const arcsym::Controller& c, const arcsym::Vec7& theta,
                                  const arcsym::PathSample& desired, Trig trig = Trig::libm);

}  // namespace arcsym_before
