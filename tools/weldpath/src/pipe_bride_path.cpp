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

}  // namespace

std::unique_ptr<WeldPath> make_pipe_bride(const arcsym::PipeBride& params) {
  return std::make_unique<PipeBridePath>(params);
}

}  // namespace weldpath
