// Forward kinematics and the geometric Jacobian of the augmented chain.
#pragma once

#include "arcsym/dh_chain.hpp"

namespace arcsym {

/// Tool frame F_7 and the 6x7 geometric Jacobian, both in the base frame F_0.
/// Jacobian column i is [z_{i-1}; z_{i-1} x (p_7 - o_{i-1})], the twist order [omega; pdot].
struct ChainState {
  Pose tool;
  Mat6x7 J;
};

/// Tool frame F_7 of the augmented chain at joint values theta (theta(6) is the virtual joint).
Pose forward_kinematics(const DhChain& chain, const Vec7& theta);

/// Tool frame and Jacobian in one pass over the chain (what the control cycle needs).
ChainState chain_state(const DhChain& chain, const Vec7& theta);

}  // namespace arcsym
