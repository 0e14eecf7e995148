#include "plots.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "arcsym/kinematics/angles.hpp"

namespace weldpath {

namespace {

/// Rows handed to gnuplot per line: two per pixel column of a panel (each is under 700 pixels
/// wide), so the line looks the same as with every row; gnuplot's pngcairo time grows with the
/// points it draws (0.3 s of CPU for 3,000 a line here, 0.2 s for 1,500).
constexpr std::size_t kPlotRows = 1400;

/// Writes about kPlotRows evenly spaced data rows of `csv` (every k-th from the first, and the
/// last, without the header) to `data`: the rows plot_rows() names. gnuplot then parses a few
/// thousand rows instead of every cycle's (70,000 for one turn at 4 ms), which was most of the
/// time a simulation with pictures took; the pictures show the same points as before.
void write_thinned(const std::string& csv, const std::string& data) {
  std::unique_ptr<FILE, int (*)(FILE*)> in(std::fopen(csv.c_str(), "rb"), &std::fclose);
  if (!in) throw std::runtime_error("cannot read " + csv);
  std::string text;
  char buf[1 << 16];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, in.get())) > 0;) text.append(buf, n);
  std::vector<std::size_t> starts;  // start of every data row
  for (std::size_t pos = text.find('\n'); pos != std::string::npos && pos + 1 < text.size();
       pos = text.find('\n', pos + 1))
    starts.push_back(pos + 1);
  const std::size_t rows = starts.size();
  std::unique_ptr<FILE, int (*)(FILE*)> out(std::fopen(data.c_str(), "wb"), &std::fclose);
  if (!out) throw std::runtime_error("cannot write " + data);
  for (const std::size_t i : plot_rows(rows)) {
    const std::size_t b = starts[i];
    const std::size_t e = i + 1 < rows ? starts[i + 1] : text.size();
    std::fwrite(text.data() + b, 1, e - b, out.get());
  }
  if (std::fflush(out.get()) != 0) throw std::runtime_error("cannot write " + data);
}

/// The thinned copy of a CSV for one picture, removed when the picture is drawn.
struct PlotData {
  std::string file;
  PlotData(const std::string& csv, const std::string& name) : file(name) {
    write_thinned(csv, file);
  }
  ~PlotData() { std::remove(file.c_str()); }
  PlotData(const PlotData&) = delete;
  PlotData& operator=(const PlotData&) = delete;
};

}  // namespace

std::vector<std::size_t> plot_rows(std::size_t rows) {
  const std::size_t every = std::max<std::size_t>(1, rows / kPlotRows);
  std::vector<std::size_t> pick;
  for (std::size_t i = 0; i < rows; i += every) pick.push_back(i);
  if (rows > 0 && (rows - 1) % every != 0) pick.push_back(rows - 1);
  return pick;
}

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

void run_at_once(const std::vector<std::function<void()>>& jobs) {
  std::vector<std::exception_ptr> errors(jobs.size());
  auto run = [&](std::size_t i) {
    try {
      jobs[i]();
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t i = 1; i < jobs.size(); ++i) threads.emplace_back(run, i);
  if (!jobs.empty()) run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

void plot_joints(const std::vector<PlotSeries>& series, const arcsym::JointLimits& limits,
                 const arcsym::Vec6& theta_bar, const std::string& title,
                 const std::string& out_png) {
  if (series.empty()) throw std::runtime_error("nothing to plot");
  std::vector<std::unique_ptr<PlotData>> data;
  for (std::size_t s = 0; s < series.size(); ++s)
    data.push_back(
        std::make_unique<PlotData>(series[s].csv, out_png + "." + std::to_string(s) + ".dat"));
  std::ostringstream g;
  g << "set terminal pngcairo size 1400,1000 font 'Sans,10'\n"
    << "set output " << gnuplot_quote(out_png) << "\n"
    << "set datafile separator ','\n"
    << "set multiplot layout 3,2 title " << gnuplot_quote(title) << "\n"
    << "set grid\nset xlabel 't [s]'\nset key top right font ',8'\n";
  for (int j = 0; j < 6; ++j) {
    const double lo = limits.min(j) * arcsym::kDegPerRad, hi = limits.max(j) * arcsym::kDegPerRad;
    const double span = hi - lo;
    g << "set ylabel 'theta" << j + 1
      << " [deg]'\n"
      // At least the limits with a little room; wider when the motion leaves them.
      << "set yrange [* < " << lo - 0.08 * span << " : " << hi + 0.08 * span << " < *]\n"
      << "plot ";
    for (std::size_t s = 0; s < series.size(); ++s) {
      g << gnuplot_quote(data[s]->file) << " using 1:($" << j + 2 << "*" << arcsym::kDegPerRad
        << ") with lines lw 2 title " << gnuplot_quote(series[s].label) << ", ";
    }
    g << lo << " with lines dt 2 lc rgb 'red' title 'limits', " << hi
      << " with lines dt 2 lc rgb 'red' notitle, " << theta_bar(j) * arcsym::kDegPerRad
      << " with lines dt 3 lc rgb 'gray40' title 'theta-bar'\n";
  }
  g << "unset multiplot\n";
  run_gnuplot(g.str(), out_png);
}

void plot_task(const std::string& csv, const std::string& title, const std::string& out_png) {
  const PlotData data(csv, out_png + ".dat");
  std::ostringstream g;
  const std::string src = gnuplot_quote(data.file);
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
