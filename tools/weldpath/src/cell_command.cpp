#include "cell_command.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/kinematics/angles.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "cell_option.hpp"
#include "plots.hpp"

namespace weldpath {

namespace {

namespace fw = arcsym::cell;
using arcsym::Pose;
using arcsym::Vec3;

Vec3 rpy_of(const arcsym::Mat3& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll), URDF's convention.
  return {std::atan2(R(2, 1), R(2, 2)), std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2))),
          std::atan2(R(1, 0), R(0, 0))};
}

const char* source_name(fw::ChainSource s) {
  switch (s) {
    case fw::ChainSource::dh:
      return "standard DH rows";
    case fw::ChainSource::modified_dh:
      return "modified (Craig) DH rows";
    case fw::ChainSource::joints:
      return "joints written out";
    case fw::ChainSource::urdf:
      return "URDF";
  }
  return "?";
}

std::string pdo_text(const arcsym::hal::canopen::PdoMapping& m) {
  std::string s;
  for (std::size_t i = 0; i < m.count; ++i) {
    char b[24];
    std::snprintf(b, sizeof b, "%s%04X:%02X/%u", i ? " " : "", m.entries[i].index,
                  m.entries[i].subindex, m.entries[i].bits);
    s += b;
  }
  return s;
}

/// Joint axes (point, direction) in the base frame at `theta`, joint 7 (the virtual joint) last,
/// and the flange and tool frames: what the picture draws.
struct ArmPicture {
  std::vector<Vec3> points, axes;
  Pose flange, tool;
};

ArmPicture arm_at(const fw::Cell& c, const arcsym::Vec6& theta) {
  ArmPicture a;
  arcsym::Vec7 q;
  q.head<6>() = theta;
  q(6) = 0.0;
  Pose T;
  if (c.model.chain.kind() == arcsym::Chain::Kind::dh) {
    const arcsym::DhChain& d = c.model.chain.dh();
    for (int i = 0; i < arcsym::kChainJoints; ++i) {
      a.points.push_back(T.p);
      a.axes.push_back(T.R.col(2));
      const Pose A = d.transform(i, q(i));
      T.p += T.R * A.p;
      T.R = T.R * A.R;
    }
  } else {
    for (const arcsym::ChainJoint& j : c.model.chain.joints().joints()) {
      T.p += T.R * j.origin.p;
      T.R = T.R * j.origin.R;
      a.points.push_back(T.p);
      a.axes.push_back(T.R * j.axis);
      T.R =
          T.R * arcsym::axis_rotation(j.axis, q(static_cast<int>(a.points.size()) - 1) + j.offset);
    }
  }
  a.flange = arcsym::flange_frame(c.model.chain, c.model.tool, theta);
  a.tool = arcsym::forward_kinematics(c.model.chain, q);
  return a;
}

void plot_arm(const fw::Cell& c, const std::string& png) {
  const ArmPicture a = arm_at(c, c.home);
  const std::string data = png + ".dat";
  {
    std::ofstream f(data);
    // Block 0: the links from the base to joint after joint, the flange and the tip; block 1:
    // joint axes and block 2 the electrode axis, as vectors (point, direction).
    f << "0 0 0\n";
    for (std::size_t i = 0; i + 1 < a.points.size(); ++i) f << a.points[i].transpose() << "\n";
    f << a.flange.p.transpose() << "\n" << a.tool.p.transpose() << "\n\n\n";
    for (std::size_t i = 0; i + 1 < a.points.size(); ++i)
      f << a.points[i].transpose() << " " << (0.1 * a.axes[i]).transpose() << "\n";
    f << "\n\n" << a.tool.p.transpose() << " " << (0.15 * a.tool.R.col(2)).transpose() << "\n";
  }
  std::ostringstream s;
  s << "set terminal pngcairo size 900,800\nset output " << gnuplot_quote(png) << "\n"
    << "set title " << gnuplot_quote("cell " + c.name + " at its home pose") << "\n"
    << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]'\nset view equal xyz\n"
    << "set view 65, 35\nset grid\nset ticslevel 0\nset xtics 0.2\nset ytics 0.2\nset ztics 0.2\n"
    << "splot " << gnuplot_quote(data) << " index 0 with linespoints lw 4 pt 7 lc rgb '#1f4e79' "
    << "title 'links (base, joints 1-6, flange, electrode tip)', '' index 1 with vectors lw 2 "
    << "lc rgb '#c55a11' title 'joint axes', '' index 2 with vectors lw 3 lc rgb '#2e7d32' "
    << "title 'electrode axis (tool z)'\n";
  run_gnuplot(s.str(), png);
  std::remove(data.c_str());
}

void show(const fw::Cell& c) {
  std::printf("cell %s: %s\n", c.name.c_str(), c.description.c_str());
  std::printf("  file: %s\n  robot: %s", c.file.c_str(), source_name(c.source));
  if (c.source == fw::ChainSource::urdf)
    std::printf(" %s, chain %s -> %s", c.urdf.c_str(), c.base_link.c_str(), c.tip_link.c_str());
  std::printf("; the core evaluates it as %s\n", c.model.chain.kind() == arcsym::Chain::Kind::dh
                                                     ? "a DH table (the fast form)"
                                                     : "a joint list");
  if (c.model.chain.kind() == arcsym::Chain::Kind::dh) {
    std::printf("\n  %-5s %-12s %10s %10s %10s %10s\n", "joint", "name", "a [m]", "d [m]",
                "alpha[deg]", "offset[deg]");
    for (int i = 0; i < arcsym::kChainJoints; ++i) {
      const arcsym::DhRow& r = c.model.chain.dh().rows()[i];
      std::printf("  %-5d %-12s %10.4f %10.4f %10.3f %10.3f\n", i + 1,
                  i < 6 ? c.joint_names[i].c_str() : "virtual", r.a, r.b,
                  r.alpha * arcsym::kDegPerRad, r.theta_offset * arcsym::kDegPerRad);
    }
  } else {
    std::printf("\n  %-5s %-22s %9s %9s %9s %8s %8s %8s  %s\n", "joint", "name", "x [m]", "y [m]",
                "z [m]", "roll", "pitch", "yaw",
                "axis (origin: fixed transform from the joint before, deg)");
    const auto& js = c.model.chain.joints().joints();
    for (int i = 0; i < arcsym::kChainJoints; ++i) {
      const Vec3 rpy = rpy_of(js[i].origin.R) * arcsym::kDegPerRad;
      std::printf("  %-5d %-22s %9.4f %9.4f %9.4f %8.2f %8.2f %8.2f  [%.3f, %.3f, %.3f]\n", i + 1,
                  i < 6 ? c.joint_names[i].c_str() : "virtual (flange * tool)", js[i].origin.p.x(),
                  js[i].origin.p.y(), js[i].origin.p.z(), rpy.x(), rpy.y(), rpy.z(), js[i].axis.x(),
                  js[i].axis.y(), js[i].axis.z());
    }
  }
  std::printf("\n  %-22s", "[deg]");
  for (int i = 0; i < 6; ++i) std::printf(" %9s%d", "joint ", i + 1);
  auto row = [](const char* label, const arcsym::Vec6& v) {
    std::printf("\n  %-22s", label);
    for (int i = 0; i < 6; ++i) std::printf(" %10.2f", v(i) * arcsym::kDegPerRad);
  };
  row("min limit", c.model.limits.min);
  row("max limit", c.model.limits.max);
  row("theta_R (mid-joint)", c.model.theta_R);
  row("home", c.home);
  arcsym::Vec6 vmax, amax;
  for (int i = 0; i < 6; ++i) {
    vmax(i) = c.drives[static_cast<std::size_t>(i)].max_velocity;
    amax(i) = c.drives[static_cast<std::size_t>(i)].max_acceleration;
  }
  row("max velocity [/s]", vmax);
  row("max accel [/s^2]", amax);
  const Vec3 trpy = rpy_of(c.model.tool.R) * arcsym::kDegPerRad;
  const Vec3 z = c.model.tool.R.col(2);
  std::printf(
      "\n\n  torch (electrode frame on the flange): xyz [%.4f, %.4f, %.4f] m, rpy [%.2f, "
      "%.2f, %.2f] deg,\n    electrode axis (tool z) [%.4f, %.4f, %.4f], %.4f m from the "
      "flange; the virtual joint 7 turns about it\n",
      c.model.tool.p.x(), c.model.tool.p.y(), c.model.tool.p.z(), trpy.x(), trpy.y(), trpy.z(),
      z.x(), z.y(), z.z(), c.model.tool.p.norm());
  std::printf("\n  %-5s %4s %12s %9s %4s %11s %24s  %-22s %-22s %s\n", "drive", "node",
              "counts/rev", "gear", "dir", "zero", "0x607D limits [counts]", "RPDO1", "TPDO1",
              "quick stop");
  for (std::size_t i = 0; i < 6; ++i) {
    const fw::CellDrive& d = c.drives[i];
    std::printf("  %-5zu %4d %12.0f %9.3f %4d %11d %11d..%-11d  %-22s %-22s %d\n", i + 1, d.node_id,
                d.encoder.counts_per_motor_rev, d.encoder.gear_ratio, d.encoder.direction,
                d.encoder.offset_counts, d.setup.min_position_counts, d.setup.max_position_counts,
                pdo_text(d.setup.rpdo1).c_str(), pdo_text(d.setup.tpdo1).c_str(),
                d.setup.quick_stop_option);
  }
}

}  // namespace

void add_cell_command(CLI::App& app, CellArgs& a) {
  CLI::App* c = app.add_subcommand("cell",
                                   "see a cell: show (tables, picture), resolve (joints "
                                   "written out, for the target)");
  c->require_subcommand(1);
  CLI::App* s = c->add_subcommand("show", "the chain, limits, torch and drives as tables");
  add_cell_option(s, a.cell);
  s->add_option("--plot", a.plot, "also draw the arm at its home pose into this PNG");
  CLI::App* r = c->add_subcommand(
      "resolve", "write the cell with its robot's joints written out (no URDF needed to read it)");
  add_cell_option(r, a.cell);
  r->add_option("--out", a.out, "file to write (default: standard output)");
}

int run_cell(const CLI::App& app, const CellArgs& a) {
  const CLI::App* c = app.get_subcommand("cell");
  const fw::Cell cell = load_cell(a.cell);
  if (c->got_subcommand("show")) {
    show(cell);
    if (!a.plot.empty()) {
      plot_arm(cell, a.plot);
      std::printf("\n  wrote %s\n", a.plot.c_str());
    }
    return 0;
  }
  const std::string text = fw::resolved_cell_text(cell);
  if (a.out.empty() || a.out == "-") {
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  std::ofstream f(a.out);
  if (!f || !(f << text)) throw std::runtime_error("cannot write " + a.out);
  std::fprintf(stderr, "weldpath: wrote %s (cell %s, joints written out)\n", a.out.c_str(),
               cell.name.c_str());
  return 0;
}

}  // namespace weldpath
