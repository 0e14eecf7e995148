#include "plots.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace weldpath {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

/// Count data rows so gnuplot can thin them to about 3000 points per line.
long rows_of(const std::string& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error("cannot read " + csv);
  long n = -1;  // header
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace

std::string gnuplot_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

void run_gnuplot(const std::string& script, const std::string& out_png) {
  const std::string script_file = out_png + ".gp";
  {
    std::ofstream f(script_file);
    if (!f) throw std::runtime_error("cannot write " + script_file);
    f << script;
  }
  const std::string cmd = "gnuplot " + gnuplot_quote(script_file) + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot start gnuplot");
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  std::remove(script_file.c_str());
  if (status != 0) {
    if (out.find("not found") != std::string::npos || status == 127 << 8)
      throw std::runtime_error("gnuplot not found: install gnuplot-nox (tools/arcsym setup)");
    std::replace(out.begin(), out.end(), '\n', ' ');  // the error stays on one line
    throw std::runtime_error("gnuplot failed for " + out_png + ": " + out.substr(0, 300));
  }
}

void plot_joints(const std::vector<PlotSeries>& series, const arcsym::JointLimits& limits,
                 const arcsym::Vec6& theta_bar, const std::string& title,
                 const std::string& out_png) {
  if (series.empty()) throw std::runtime_error("nothing to plot");
  const long every = std::max(1L, rows_of(series.front().csv) / 3000);
  std::ostringstream g;
  g << "set terminal pngcairo size 1400,1000 font 'Sans,10'\n"
    << "set output " << gnuplot_quote(out_png) << "\n"
    << "set datafile separator ','\n"
    << "set multiplot layout 3,2 title " << gnuplot_quote(title) << "\n"
    << "set grid\nset xlabel 't [s]'\nset key top right font ',8'\n";
  for (int j = 0; j < 6; ++j) {
    const double lo = limits.min(j) * kDeg, hi = limits.max(j) * kDeg;
    const double span = hi - lo;
    g << "set ylabel 'theta" << j + 1
      << " [deg]'\n"
      // At least the limits with a little room; wider when the motion leaves them.
      << "set yrange [* < " << lo - 0.08 * span << " : " << hi + 0.08 * span << " < *]\n"
      << "plot ";
    for (std::size_t s = 0; s < series.size(); ++s) {
      g << gnuplot_quote(series[s].csv) << " every " << every << "::1 using 1:($" << j + 2 << "*"
        << kDeg << ") with lines lw 2 title " << gnuplot_quote(series[s].label) << ", ";
    }
    g << lo << " with lines dt 2 lc rgb 'red' title 'limits', " << hi
      << " with lines dt 2 lc rgb 'red' notitle, " << theta_bar(j) * kDeg
      << " with lines dt 3 lc rgb 'gray40' title 'theta-bar'\n";
  }
  g << "unset multiplot\n";
  run_gnuplot(g.str(), out_png);
}

void plot_task(const std::string& csv, const std::string& title, const std::string& out_png) {
  const long every = std::max(1L, rows_of(csv) / 3000);
  std::ostringstream g;
  const std::string src = gnuplot_quote(csv) + " every " + std::to_string(every) + "::1";
  g << "set terminal pngcairo size 1400,800 font 'Sans,10'\n"
    << "set output " << gnuplot_quote(out_png) << "\n"
    << "set datafile separator ','\n"
    << "set multiplot layout 2,1 title " << gnuplot_quote(title) << "\n"
    << "set grid\nset xlabel 't [s]'\nset key outside right\n"
    << "set ylabel 'tip position [m]'\n"
    << "plot " << src << " using 1:9 w l lw 2 t 'p_x', " << src << " using 1:10 w l lw 2 t 'p_y', "
    << src << " using 1:11 w l lw 2 t 'p_z'\n"
    << "set ylabel 'tool axis q'\nset yrange [-1.05:1.05]\n"
    << "plot " << src << " using 1:12 w l lw 2 t 'q_x', " << src << " using 1:13 w l lw 2 t 'q_y', "
    << src << " using 1:14 w l lw 2 t 'q_z'\n"
    << "unset multiplot\n";
  run_gnuplot(g.str(), out_png);
}

}  // namespace weldpath
