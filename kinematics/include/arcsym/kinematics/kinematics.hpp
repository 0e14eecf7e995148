/// \file
/// Forward kinematics and the geometric Jacobian of the augmented chain, for a DH table, a joint
/// list, or whichever of the two a Chain holds.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include "arcsym/kinematics/chain.hpp"

namespace arcsym {

/// Tool frame F_7 and the 6x7 geometric Jacobian, both in the base frame F_0.
/// Jacobian column i is [a_i; a_i x (p_7 - o_i)], a_i and o_i being joint i's axis and a point on
/// it in the base frame; the twist order is [omega; pdot].
struct ChainState {
  Pose tool;  ///< tool frame F_7 in the base frame F_0 (R, and p in m)
  Mat6x7 J;   ///< geometric Jacobian, 6x7, rows [omega; pdot], columns the joints (7 = virtual)
};

/// sin and cos of the joint angle q (rad) exactly as forward_kinematics() and chain_state() take
/// them: within one unit in the last place of the true values and the same bits on every C
/// library (the core's own range reduction and series, not libm's; libm for |q| > 10^5 rad or a
/// non-finite q).
void joint_sin_cos(double q, double& s, double& c);

/// Tool frame F_7 of the augmented chain at joint values theta (theta(6) is the virtual joint).
Pose forward_kinematics(const DhChain& chain, const Vec7& theta);
/// Tool frame F_7 of a joint-list chain at theta (theta(6) is the virtual joint).
Pose forward_kinematics(const JointChain& chain, const Vec7& theta);
/// Tool frame F_7 of either chain form at theta (dispatches on Chain::kind()).
Pose forward_kinematics(const Chain& chain, const Vec7& theta);

/// Tool frame and Jacobian in one pass over the chain (what the control cycle needs).
ChainState chain_state(const DhChain& chain, const Vec7& theta);
/// Tool frame and Jacobian of a joint-list chain in one pass.
ChainState chain_state(const JointChain& chain, const Vec7& theta);
/// Tool frame and Jacobian of either chain form in one pass.
ChainState chain_state(const Chain& chain, const Vec7& theta);

/// Frame of the flange (F_6 of a DH table, the tip link of a URDF) at the six robot joint values,
/// without the torch and the virtual joint. `tool` is the electrode frame in the flange frame:
/// a joint list's virtual joint has origin = (joint 6 to flange) * tool, which this undoes.
Pose flange_frame(const Chain& chain, const Pose& tool, const Vec6& theta);

}  // namespace arcsym
