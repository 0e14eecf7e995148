#include "arcsym/firmware/path_step.hpp"

namespace arcsym::firmware {

PathStep plan_path_step(const Controller& core, const SupervisionLimits& limits,
                        const JointBand& band, const CommandedMotion& motion,
                        const PathSample& sample, double dt) {
  Vec7 state;
  state.head<6>() = motion.theta;
  state(6) = motion.virtual_joint;
  PathStep s{control_cycle(core, state, sample)};  // the result is built in place, not copied
  s.next = s.core.theta_next.head<6>();
  s.verdict = check_command(limits, band, motion.theta, motion.rate, s.next, s.core,
                            core.config.min_rcond, dt);
  s.rate = (s.next - motion.theta) / dt;
  return s;
}

void take_path_step(CommandedMotion& motion, const PathStep& step) {
  motion.rate = step.rate;
  motion.theta = step.next;
  motion.virtual_joint = step.core.theta_next(6);
}

}  // namespace arcsym::firmware
