#include "arcsym/cell/cell.hpp"

#include <numbers>

#include "arcsym/cell/cell_configs.hpp"

namespace arcsym::cell {

Cell puma560_cell() {
  Cell c;
  c.name = "puma560-torch";
  c.description = "Puma 560 with the paper's generic arc-welding torch (Table 1)";
  c.file = "built-in";
  c.source = ChainSource::dh;
  for (int i = 0; i < kRobotJoints; ++i) c.joint_names[i] = "joint " + std::to_string(i + 1);
  c.model = puma560_welding_torch();
  c.home << std::numbers::pi / 2, -std::numbers::pi / 3, std::numbers::pi, 0.0,
      std::numbers::pi / 3, 0.0;
  const auto encoders = hal::puma560_encoders();
  // What the emulated drives can do; weldctl supervises below it (weldctl.toml [supervision]).
  const double vmax[kRobotJoints] = {3.0, 3.0, 3.0, 5.0, 5.0, 5.0};
  const double amax[kRobotJoints] = {15.0, 15.0, 15.0, 30.0, 30.0, 30.0};
  for (int i = 0; i < kRobotJoints; ++i) {
    CellDrive& d = c.drives[static_cast<std::size_t>(i)];
    d.node_id = static_cast<std::uint8_t>(i + 1);
    d.encoder = encoders[static_cast<std::size_t>(i)];
    d.max_velocity = vmax[i];
    d.max_acceleration = amax[i];
    const CountLimits counts =
        joint_limit_counts(d.encoder, c.model.limits.min(i), c.model.limits.max(i));
    d.setup.min_position_counts = counts.min_counts;
    d.setup.max_position_counts = counts.max_counts;
  }
  return c;
}

}  // namespace arcsym::cell
