#include "weld_path.hpp"

#include <algorithm>

#include "turn_report.hpp"

namespace weldpath {

namespace {

class PipeBridePath final : public WeldPath {
 public:
  explicit PipeBridePath(const arcsym::PipeBride& p) : p_(p) {}
  arcsym::PathSample sample(double t) const override { return arcsym::pipe_bride_sample(p_, t); }
  double duration() const override { return p_.period_s; }
  bool closed() const override { return true; }
  std::string name() const override { return "pipe-bride"; }

 private:
  arcsym::PipeBride p_;
};

class PipeBrideRunPath final : public WeldPath {
 public:
  explicit PipeBrideRunPath(const arcsym::PipeBrideRun& r) : r_(r) {}
  arcsym::PathSample sample(double t) const override {
    return arcsym::pipe_bride_run_sample(r_, t);
  }
  double duration() const override { return arcsym::pipe_bride_run_duration(r_); }
  bool closed() const override { return false; }  // one pass; its turns are inside it
  std::string name() const override {
    return "pipe-bride (" + turns_of_text(r_.turns, r_.path.period_s, r_.ramp_s) + ")";
  }
  /// Turn j ends where the path parameter reaches j T: at j T + ramp/2 while the run is at full
  /// speed (arcsym::pipe_bride_run_sample), the last at the end of the run, at rest. Turns
  /// shorter than the ramp have no full-speed stretch to end in: then one pass, no turns.
  std::vector<double> turn_ends() const override {
    const double T = r_.path.period_s;
    if (r_.turns < 2 || T < r_.ramp_s) return {};
    std::vector<double> ends;
    for (int j = 1; j < r_.turns; ++j) ends.push_back(j * T + 0.5 * std::max(r_.ramp_s, 0.0));
    ends.push_back(duration());
    return ends;
  }
  bool ends_at_rest() const override { return r_.ramp_s > 0.0; }

 private:
  arcsym::PipeBrideRun r_;
};

}  // namespace

std::unique_ptr<WeldPath> make_pipe_bride_run(const arcsym::PipeBrideRun& run) {
  return std::make_unique<PipeBrideRunPath>(run);
}

std::unique_ptr<WeldPath> make_pipe_bride(const arcsym::PipeBride& params) {
  return std::make_unique<PipeBridePath>(params);
}

}  // namespace weldpath
