#include "eigen_checked.hpp"

#include <numbers>

#include "arcsym/kinematics/angles.hpp"
#include "arcsym/kinematics/robot_model.hpp"

namespace arcsym {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

JointLimits puma560_limits() {
  JointLimits l;
  l.min << deg_to_rad(-160), deg_to_rad(-225), deg_to_rad(-45), deg_to_rad(-110), deg_to_rad(-100),
      deg_to_rad(-266);
  l.max << deg_to_rad(160), deg_to_rad(45), deg_to_rad(225), deg_to_rad(170), deg_to_rad(100),
      deg_to_rad(266);
  return l;
}

RobotModel puma560_welding_torch() {
  RobotModel m;
  //              a        b        alpha
  m.chain = DhChain({{{0.0, 0.0, -kPi / 2},
                      {0.4318, 0.0, 0.0},
                      {-0.0203, 0.1491, kPi / 2},
                      {0.0, 0.4330, -kPi / 2},
                      {0.0, 0.0, kPi / 2},
                      {0.0, 0.7294, kPi / 6},
                      {0.0, -0.2000, 0.0}}});
  // Table 1 folds the torch's reach and bend into row 6 (b6 = 0.7294 m, alpha6 = pi/6): F_6 is the
  // flange of this model, and the electrode frame lies 0.2 m back along its z axis (b7).
  m.tool.p << 0.0, 0.0, -0.2000;
  m.limits = puma560_limits();
  m.theta_R << 0.0, -kPi / 2, kPi / 2, 0.0, 0.0, 0.0;
  return m;
}

Vec6 half_ranges(const JointLimits& limits) {
  return 0.5 * (limits.max - limits.min);
}

Vec6 limit_margins(const JointLimits& limits, const Vec6& theta) {
  return (theta - limits.min).cwiseMin(limits.max - theta);
}

}  // namespace arcsym
