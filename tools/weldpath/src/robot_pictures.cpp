#include "robot_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "arcsym/kinematics/joint_chain.hpp"
#include "plots.hpp"
#include "seam_geometry.hpp"

namespace weldpath {

using arcsym::Vec3;

std::vector<Vec3> stick_figure(const arcsym::RobotModel& model, const arcsym::Vec7& theta) {
  const arcsym::JointChain chain = model.chain.kind() == arcsym::Chain::Kind::dh
                                       ? arcsym::to_joint_chain(model.chain.dh())
                                       : model.chain.joints();
  std::vector<Vec3> out{Vec3::Zero()};
  arcsym::Pose T;
  for (int i = 0; i < arcsym::kChainJoints; ++i) {
    const arcsym::ChainJoint& j = chain.joints()[static_cast<std::size_t>(i)];
    T = {T.R * j.origin.R, T.R * j.origin.p + T.p};
    // Joints that share an origin (a wrist) would be drawn as one point: keep them distinct.
    if ((T.p - out.back()).norm() > 1e-9 || i == arcsym::kChainJoints - 1) out.push_back(T.p);
    T.R = T.R * arcsym::axis_rotation(j.axis, theta(i) + j.offset);
  }
  out.back() = T.R * chain.tip().p + T.p;  // the tool point (the tip transform, usually none)
  return out;
}

namespace {

/// One gnuplot data block per figure: the arm (all but the last link) and the torch (last link).
void write_figure(std::ostream& f, const std::vector<Vec3>& pts) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    f << pts[i].x() << " " << pts[i].y() << " " << pts[i].z() << "\n";
  f << "\n";
  const Vec3& a = pts[pts.size() - 2];
  const Vec3& b = pts.back();
  f << a.x() << " " << a.y() << " " << a.z() << "\n"
    << b.x() << " " << b.y() << " " << b.z() << "\n";
  f << "\n\n";
}

/// Axis ranges that hold everything with a little room, equal in x, y and z (no distortion).
std::string ranges(const std::vector<Vec3>& all) {
  Vec3 lo = all.front(), hi = all.front();
  for (const Vec3& p : all) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double half = 0.55 * (hi - lo).maxCoeff() + 0.02;
  const Vec3 mid = 0.5 * (lo + hi);
  std::ostringstream s;
  const char* ax[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    s << "set " << ax[i] << "range [" << mid(i) - half << ":" << mid(i) + half << "]\n";
  return s.str();
}

}  // namespace

PartPicture part_picture(const WeldProgram& program, const arcsym::Pose& placement, double strip,
                         double axis) {
  PartPicture out;
  auto base = [&](const Vec3& p) -> Vec3 { return placement.R * p + placement.p; };
  for (const Seam& seam : program.seams) {
    const SeamCurve curve(seam.points);
    const double length = curve.length();
    // The line every 2 mm (at most 400 points); the strips' rungs about every 10 mm.
    const auto line_n = static_cast<int>(std::clamp(std::ceil(length / 0.002), 1.0, 400.0));
    const auto strip_n = static_cast<int>(std::clamp(std::ceil(length / 0.01), 1.0, 60.0));
    std::vector<Vec3> line;
    for (int i = 0; i <= line_n; ++i) line.push_back(base(curve.at(length * i / line_n).p));
    out.seams.push_back(std::move(line));
    // Each surface runs from the seam away from the other one (the plate of a fillet towards
    // the wall's normal, the wall up the plate's); a seam on one surface has it on both sides.
    std::array<std::vector<Vec3>, 2> first, second;
    for (int i = 0; i <= strip_n; ++i) {
      const SeamFrame f = curve.at(length * i / strip_n);
      Vec3 a, b;
      if (f.two_surfaces) {
        a = (f.n2 - f.n2.dot(f.n1) * f.n1).normalized();
        b = (f.n1 - f.n1.dot(f.n2) * f.n2).normalized();
      } else {
        a = f.t.cross(f.n1).normalized();
        b = -a;
      }
      first[0].push_back(base(f.p));
      first[1].push_back(base(f.p + strip * a));
      second[0].push_back(base(f.p));
      second[1].push_back(base(f.p + strip * b));
    }
    out.surfaces.push_back(std::move(first));
    out.surfaces.push_back(std::move(second));
  }
  out.frame = {placement.p, base(Vec3(axis, 0, 0)), base(Vec3(0, axis, 0)), base(Vec3(0, 0, axis))};
  return out;
}

namespace {

/// Where the part's blocks start in the plot's data (after the path and the figures).
struct PartBlocks {
  int seams_at = 0;     ///< one block per seam
  int surfaces_at = 0;  ///< one block per surface strip
  int frame_at = 0;     ///< the part frame's three axes
};

/// The plot's data, gnuplot blocks into f: block 0 the tip's path (about 1500 points), blocks
/// 1..instants the figures at the chosen instants, then the animation's frames, then the part
/// (o.part). Fills all with every point drawn (for the ranges). Returns where the part's blocks
/// start.
PartBlocks write_robot_data(const std::vector<TrajectoryRow>& rows, const arcsym::RobotModel& model,
                            const RobotPictureOptions& o, std::ostringstream& f,
                            std::vector<Vec3>& all) {
  const std::size_t n = rows.size();
  // The tip's path (about 1500 points), the figures at the chosen instants, then the part.
  auto point = [&](const Vec3& p) {
    f << p.x() << " " << p.y() << " " << p.z() << "\n";
    all.push_back(p);
  };
  const std::size_t every = std::max<std::size_t>(1, n / 1500);
  for (std::size_t k = 0; k < n; k += every) point(stick_figure(model, rows[k].theta).back());
  f << "\n\n";  // block 0: the path
  auto figure_at = [&](std::size_t k) {
    const std::vector<Vec3> pts = stick_figure(model, rows[std::min(k, n - 1)].theta);
    all.insert(all.end(), pts.begin(), pts.end());
    write_figure(f, pts);
  };
  for (int i = 0; i < o.instants; ++i)  // blocks 1..instants
    figure_at(static_cast<std::size_t>(i) * (n - 1) /
              static_cast<std::size_t>(std::max(1, o.instants - 1)));
  for (int i = 0; i < o.frames; ++i)  // the animation's frames
    figure_at(static_cast<std::size_t>(i) * (n - 1) /
              static_cast<std::size_t>(std::max(1, o.frames - 1)));
  // The part: a block per seam, a block per surface strip (two scans, which gnuplot draws as a
  // mesh: the seam, the far edge and rungs between them), one block of the frame's three axes.
  const PartPicture& part = o.part;
  PartBlocks blocks;
  blocks.seams_at = 1 + o.instants + o.frames;
  blocks.surfaces_at = blocks.seams_at + static_cast<int>(part.seams.size());
  blocks.frame_at = blocks.surfaces_at + static_cast<int>(part.surfaces.size());
  for (const std::vector<Vec3>& line : part.seams) {
    for (const Vec3& p : line) point(p);
    f << "\n\n";
  }
  for (const auto& strip : part.surfaces) {
    for (const Vec3& p : strip[0]) point(p);
    f << "\n";
    for (const Vec3& p : strip[1]) point(p);
    f << "\n\n";
  }
  if (part.frame.size() == 4) {
    for (int i = 1; i <= 3; ++i) {
      const Vec3 d = part.frame[static_cast<std::size_t>(i)] - part.frame[0];
      f << part.frame[0].x() << " " << part.frame[0].y() << " " << part.frame[0].z() << " " << d.x()
        << " " << d.y() << " " << d.z() << "\n";
      all.push_back(part.frame[static_cast<std::size_t>(i)]);
    }
    all.push_back(part.frame[0]);
    f << "\n\n";
  }
  return blocks;
}

/// What every panel draws under the arm, as the first terms of a splot command reading data
/// file d: the part's surfaces, the tip's path, and over it the seams (the weld's tip path
/// weaves about them), then the part frame's axes.
std::string under_the_arm(const std::string& d, const PartPicture& part, const PartBlocks& b) {
  std::ostringstream under;
  if (!part.surfaces.empty())
    under << d << " index " << b.surfaces_at << ":" << b.frame_at - 1
          << " with lines lw 0.8 lc rgb 'gray60' title 'part (near its seams)', ";
  under << d << " index 0 with lines lw 1.5 lc rgb '#ff7f0e' title 'electrode tip path', ";
  if (!part.seams.empty())
    under << d << " index " << b.seams_at << ":" << b.surfaces_at - 1
          << " with lines lw 2.5 lc rgb '#d62728' title 'seams', ";
  if (part.frame.size() == 4) {
    const char* colour[3] = {"#d62728", "#2ca02c", "#1f77b4"};
    for (int i = 0; i < 3; ++i)
      under << d << " index " << b.frame_at << " every ::" << i << "::" << i
            << " with vectors lw 2 lc rgb '" << colour[i] << "' "
            << (i == 0 ? "title 'part frame x, y, z'" : "notitle") << ", ";
  }
  return under.str();
}

/// The settings both pictures share: data format, equal axes, labels, grid, key, and the ranges
/// that hold all.
std::string common_settings(const std::vector<Vec3>& all) {
  std::ostringstream common;
  common << "set datafile separator whitespace\nset view equal xyz\nset ticslevel 0\n"
         << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]' rotate parallel\n"
         << "set grid\nset key top left font ',9'\n"
         << ranges(all);
  return common.str();
}

/// robot.png's script: a column per instant, a row per viewpoint; each panel the arm at that
/// instant over the part and the whole path of the tip (under, reading data file d).
std::string robot_png_script(const std::vector<TrajectoryRow>& rows, const std::string& title,
                             const std::string& out_dir, const RobotPictureOptions& o,
                             const std::string& d, const std::string& common,
                             const std::string& under) {
  const std::size_t n = rows.size();
  std::ostringstream g;
  g << "set terminal pngcairo size 1800,950 font 'Sans,10'\n"
    << "set output " << gnuplot_quote(out_dir + "/robot.png") << "\n"
    << common << "set multiplot layout 2," << o.instants << " title " << gnuplot_quote(title)
    << " font ',13'\n";
  for (int view = 0; view < 2; ++view)
    for (int i = 0; i < o.instants; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) * (n - 1) /
                            static_cast<std::size_t>(std::max(1, o.instants - 1));
      char label[160];
      const std::string what = o.describe ? o.describe(k) : "";
      std::snprintf(label, sizeof label, "t = %.1f s%s%s, %s", rows[k].t, what.empty() ? "" : ": ",
                    what.c_str(), view == 0 ? "oblique" : "from the front (along +y)");
      g << (view == 0 ? "set view 62,32\n" : "set view 90,0\n") << "set title "
        << gnuplot_quote(label) << "\n"
        << (i == 0 && view == 0 ? "set key top left\n" : "unset key\n") << "splot " << under << d
        << " index " << i + 1
        << " every :::0::0 with linespoints lw 3 pt 7 ps 1.1 lc rgb '#1f77b4' title 'arm', " << d
        << " index " << i + 1 << " every :::1::1 with lines lw 5 lc rgb 'gray30' title 'torch'\n";
    }
  g << "unset multiplot\n";
  return g.str();
}

/// robot.gif's script: one frame per o.frames instant, the arm over the part and the tip's path.
std::string robot_gif_script(const std::vector<TrajectoryRow>& rows, const std::string& title,
                             const std::string& out_dir, const RobotPictureOptions& o,
                             const std::string& d, const std::string& common,
                             const std::string& under) {
  const std::size_t n = rows.size();
  std::ostringstream a;
  a << "set terminal gif animate delay " << o.frame_delay_cs
    << " loop 0 size 720,600 font 'Sans,10'\n"
    << "set output " << gnuplot_quote(out_dir + "/robot.gif") << "\n"
    << common << "set view 62,32\n";
  for (int i = 0; i < o.frames; ++i) {
    const std::size_t k =
        static_cast<std::size_t>(i) * (n - 1) / static_cast<std::size_t>(std::max(1, o.frames - 1));
    const int figure = 1 + o.instants + i;
    const std::string what = o.describe ? o.describe(k) : "";
    char label[160];
    std::snprintf(label, sizeof label, "t = %.1f s%s%s", rows[k].t, what.empty() ? "" : ": ",
                  what.c_str());
    a << "set title " << gnuplot_quote(title + ", " + label) << "\n"
      << "splot " << under << d << " index " << figure
      << " every :::0::0 with linespoints lw 3 pt 7 ps 1 lc rgb '#1f77b4' title 'arm', " << d
      << " index " << figure << " every :::1::1 with lines lw 5 lc rgb 'gray30' title 'torch'\n";
  }
  return a.str();
}

}  // namespace

RobotPlot robot_plot(const std::vector<TrajectoryRow>& rows, const arcsym::RobotModel& model,
                     const std::string& title, const std::string& out_dir,
                     const std::string& data_file, const RobotPictureOptions& o) {
  if (rows.empty()) throw std::runtime_error("nothing to draw");
  std::vector<Vec3> all;
  std::ostringstream f;
  f.precision(6);
  const PartBlocks blocks = write_robot_data(rows, model, o, f, all);
  const std::string d = gnuplot_quote(data_file);
  const std::string under = under_the_arm(d, o.part, blocks);
  const std::string common = common_settings(all);
  return {f.str(), robot_png_script(rows, title, out_dir, o, d, common, under),
          robot_gif_script(rows, title, out_dir, o, d, common, under)};
}

void draw_robot(const std::vector<TrajectoryRow>& rows, const arcsym::RobotModel& model,
                const std::string& title, const std::string& out_dir,
                const RobotPictureOptions& o) {
  const std::string data = out_dir + "/robot.dat";
  const RobotPlot plot = robot_plot(rows, model, title, out_dir, data, o);
  {
    std::ofstream f(data);
    if (!f || !(f << plot.data)) throw std::runtime_error("cannot write " + data);
  }
  // The animation (the longer job) and the still drawn at once, from the one data file.
  struct RemoveData {
    const std::string& file;
    ~RemoveData() { std::remove(file.c_str()); }
  } remove_data{data};
  std::vector<std::function<void()>> jobs;
  if (o.frames > 0 && o.animate)
    jobs.push_back([&] { run_gnuplot(plot.animation, out_dir + "/robot.gif"); });
  jobs.push_back([&] { run_gnuplot(plot.still, out_dir + "/robot.png"); });
  run_at_once(jobs);
}

}  // namespace weldpath
