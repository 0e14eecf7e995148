#include "sampled_prediction.hpp"

#include <stdexcept>

#include "arcsym/cell/cell_configs.hpp"
#include "arcsym/firmware/path_validator.hpp"

namespace weldpath {

std::unique_ptr<WeldPath> sampled_prediction_path(const std::vector<PathPoint>& samples, double dt,
                                                  const std::string& name, SimulationOptions& o) {
  if (samples.empty()) throw std::runtime_error(name + ": no samples");
  arcsym::firmware::WeldctlConfig wc;
  wc.cell.model = o.controller.model;
  wc.controller = arcsym::cell::controller_settings(o.controller);
  wc.placement = o.placement;
  const arcsym::firmware::PathValidator validator(wc);
  const arcsym::firmware::FirstFrame first =
      validator.first_frame(o.seed, {samples.front().p, samples.front().q});
  o.seed = first.seed;
  // One turn is what weldctl runs of a file, closed or not: every sample once, the last at rest.
  return make_sampled_path(samples, dt, name, first.x_axis, o.turns > 1);
}

}  // namespace weldpath
