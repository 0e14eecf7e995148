// The paper's pictures from trajectory.csv, drawn by gnuplot (pngcairo): joints.png (Figures
// 1-3: joint positions with their limits) and task.png (Figures 4-6: tip position, tool axis).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "arcsym/kinematics/robot_model.hpp"

namespace weldpath {

struct PlotSeries {
  std::string csv;    ///< a trajectory.csv
  std::string label;  ///< legend entry
};

/// Writes out_png with one panel per robot joint, limits dashed, theta_bar dotted.
/// Throws std::runtime_error (with gnuplot's complaint) when gnuplot is missing or fails.
void plot_joints(const std::vector<PlotSeries>& series, const arcsym::JointLimits& limits,
                 const arcsym::Vec6& theta_bar, const std::string& title,
                 const std::string& out_png);

/// The rows a picture draws of a CSV with `rows` data rows: about 1,400 evenly spaced ones (every
/// k-th from the first, and the last). A file of these rows alone is drawn the same.
std::vector<std::size_t> plot_rows(std::size_t rows);

/// A string as one gnuplot single-quoted word.
std::string gnuplot_quote(const std::string& s);

/// Runs a gnuplot script that writes out_png; throws std::runtime_error with gnuplot's own
/// complaint (or the package to install when gnuplot is missing).
void run_gnuplot(const std::string& script, const std::string& out_png);

/// Runs the jobs (each drawing pictures, most of it a gnuplot process's work) at once, one
/// thread each, the first on the calling thread; waits for all and then rethrows the first
/// job's exception, if any threw.
void run_at_once(const std::vector<std::function<void()>>& jobs);

/// Tip position and tool axis against time.
void plot_task(const std::string& csv, const std::string& title, const std::string& out_png);

}  // namespace weldpath
