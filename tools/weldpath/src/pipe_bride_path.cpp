#include "weld_path.hpp"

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
    return "pipe-bride (" + std::to_string(r_.turns) + " turn(s) of " +
           std::to_string(r_.path.period_s) + " s, ramps " + std::to_string(r_.ramp_s) + " s)";
  }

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
