// A weld path as the host tool sees it: a function of time giving the desired tool frame and
// twist in the part frame, plus its duration. The firmware gets the same samples over the wire.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "arcsym/kinematics/pipe_bride.hpp"

namespace weldpath {

class WeldPath {
 public:
  virtual ~WeldPath() = default;
  /// Desired frame and twist at t in the part frame; t in [0, duration()].
  virtual arcsym::PathSample sample(double t) const = 0;
  /// Duration of one pass [s].
  virtual double duration() const = 0;
  /// True when the path ends where it starts (so turns can repeat).
  virtual bool closed() const = 0;
  virtual std::string name() const = 0;
  /// Times [s] at which the turns inside one pass end (the last is duration()), for a pass that
  /// holds several turns; empty when the pass is a single turn or has no turns.
  virtual std::vector<double> turn_ends() const { return {}; }
  /// True when the pass ends at rest (a ramp down to zero speed), so its last turn does not end
  /// as the turns before it did.
  virtual bool ends_at_rest() const { return false; }
};

std::unique_ptr<WeldPath> make_pipe_bride(const arcsym::PipeBride& params = {});

/// The pipe-bride as one pass of `run.turns` turns from rest to rest (arcsym::PipeBrideRun):
/// what weldctl executes for a parametric pipe-bride request, sample for sample.
std::unique_ptr<WeldPath> make_pipe_bride_run(const arcsym::PipeBrideRun& run);

}  // namespace weldpath
