// TomlReader (arcsym/cell/toml_reader.hpp) is the start-up files' reader: the same checks and
// messages for a program as for weldctl.toml and the cell file. toml++ in its no-exceptions
// mode, as there.
#include "program_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "arcsym/kinematics/angles.hpp"

#include "arcsym/cell/toml_reader.hpp"
#include "path_interpolation.hpp"

namespace weldpath {

using arcsym::Vec3;
using arcsym::cell::detail::TomlReader;

namespace {

constexpr double kMm = 1e-3;

/// mm -> m, deg -> rad readers on top of TomlReader's checked numbers.
struct Reader {
  TomlReader& r;
  const toml::table* t;
  std::string sec;
  void mm(const char* key, double& out, double lo_mm, double hi_mm) {
    double v = out / kMm;
    r.number(t, sec, key, v, lo_mm, hi_mm);
    out = v * kMm;
  }
  void deg(const char* key, double& out, double lo, double hi) {
    double v = out / arcsym::kRadPerDeg;
    r.number(t, sec, key, v, lo, hi);
    out = arcsym::deg_to_rad(v);
  }
  void mm3(const char* key, Vec3& out) {
    Vec3 v = out / kMm;
    r.numbers<3>(t, sec, key, v, -1e5, 1e5);
    out = v * kMm;
  }
  void unit3(const char* key, Vec3& out) {
    Vec3 v = out;
    r.numbers<3>(t, sec, key, v, -1e3, 1e3);
    if (r.failed()) return;
    if (v.norm() < 1e-9)
      return r.fail(TomlReader::node(t, key), sec + "." + key + " has zero length");
    out = v.normalized();
  }
};

int line_of(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

void read_weave(TomlReader& r, const toml::table& t, const std::string& sec, Seam& s) {
  r.only_keys(t, sec, {"pattern", "amplitude_mm", "frequency_hz", "dwell_s"});
  Reader rd{r, &t, sec};
  std::string pattern = "sine";
  r.text(&t, sec, "pattern", pattern);
  if (pattern == "sine")
    s.weave.pattern = WeavePattern::sine;
  else if (pattern == "triangle")
    s.weave.pattern = WeavePattern::triangle;
  else if (pattern == "trapezoid")
    s.weave.pattern = WeavePattern::trapezoid;
  else if (pattern == "none")
    s.weave.pattern = WeavePattern::none;
  else
    r.fail(t.get("pattern"),
           sec + ".pattern must be sine, triangle, trapezoid or none (got '" + pattern + "')");
  rd.mm("amplitude_mm", s.weave.amplitude, 0.0, 50.0);
  r.number(&t, sec, "frequency_hz", s.weave.frequency, 0.0, 20.0);
  r.number(&t, sec, "dwell_s", s.weave.dwell, 0.0, 10.0);
  if (r.failed() || s.weave.pattern == WeavePattern::none) return;
  if (!(s.weave.amplitude > 0.0) || !(s.weave.frequency > 0.0))
    return r.fail(&t, sec + ": a weave needs amplitude_mm > 0 and frequency_hz > 0");
  if (s.weave.pattern == WeavePattern::trapezoid &&
      !(2.0 * s.weave.dwell < 0.8 / s.weave.frequency))
    return r.fail(
        t.get("dwell_s") ? t.get("dwell_s") : &t,
        sec + ".dwell_s: two dwells must leave time to cross (2 x dwell < 0.8 / frequency)");
  if (s.weave.pattern != WeavePattern::trapezoid && t.get("dwell_s"))
    return r.fail(t.get("dwell_s"), sec + ".dwell_s is for the trapezoid pattern only");
}

/// The keys every seam may have, whatever its type.
const std::initializer_list<const char*> kCommonSeamKeys = {"name",
                                                            "type",
                                                            "speed_mm_s",
                                                            "work_angle_deg",
                                                            "travel_angle_deg",
                                                            "stick_out_mm",
                                                            "bead_width_mm",
                                                            "approach_mm",
                                                            "retract_mm",
                                                            "arc_start_mm",
                                                            "arc_end_mm",
                                                            "wire_feed_m_min",
                                                            "weave"};

/// Fails r on every key of seam table t (named sec) that is neither common nor one of own, the
/// keys of its type.
void check_seam_keys(TomlReader& r, const toml::table& t, const std::string& sec,
                     const std::string& type, std::initializer_list<const char*> own) {
  std::vector<const char*> all(kCommonSeamKeys);
  all.insert(all.end(), own.begin(), own.end());
  const std::set<std::string> known(all.begin(), all.end());
  for (const auto& [k, v] : t)
    if (!known.count(std::string(k.str())))
      r.fail(&v, "unknown key " + sec + "." + std::string(k.str()) + " for a seam of type '" +
                     type + "'");
}

/// A pipe-bride seam's circle (radius, centre, start and sweep). Fills s.points.
void read_pipe_bride_seam(TomlReader& r, Reader& rd, Seam& s) {
  check_seam_keys(r, *rd.t, rd.sec, s.type, {"radius_mm", "center_mm", "start_deg", "sweep_deg"});
  double radius = 0.1, start = 0.0, sweep = 2.0 * std::numbers::pi;
  Vec3 center(0.0, 0.6, -0.59);
  rd.mm("radius_mm", radius, 1.0, 5000.0);
  rd.mm3("center_mm", center);
  rd.deg("start_deg", start, -720.0, 720.0);
  rd.deg("sweep_deg", sweep, -360.0, 360.0);
  if (!r.failed()) s.points = pipe_bride_seam(radius, center, start, sweep);
}

/// A saddle seam: a branch pipe's intersection with a main pipe. Fills s.points.
void read_saddle_seam(TomlReader& r, Reader& rd, Seam& s) {
  const toml::table& t = *rd.t;
  const std::string& sec = rd.sec;
  check_seam_keys(r, t, sec, s.type,
                  {"branch_radius_mm", "main_radius_mm", "axis_angle_deg", "offset_mm",
                   "main_axis_point_mm", "yaw_deg", "start_deg", "sweep_deg"});
  SaddleGeometry g;
  rd.mm("branch_radius_mm", g.branch_radius, 1.0, 5000.0);
  rd.mm("main_radius_mm", g.main_radius, 1.0, 5000.0);
  rd.deg("axis_angle_deg", g.axis_angle, 30.0, 150.0);
  rd.mm("offset_mm", g.offset, -5000.0, 5000.0);
  rd.mm3("main_axis_point_mm", g.main_axis_point);
  rd.deg("yaw_deg", g.yaw, -360.0, 360.0);
  rd.deg("start_deg", g.start_angle, -720.0, 720.0);
  rd.deg("sweep_deg", g.sweep, -360.0, 360.0);
  if (!r.failed()) {
    try {
      s.points = saddle_seam(g);
    } catch (const std::runtime_error& e) {
      r.fail(&t, sec + ": " + e.what());
    }
  }
}

/// A fillet seam: a straight line between two plates given by their normals. Fills s.points.
/// False after a failure that ends the seam's reading.
bool read_fillet_seam(TomlReader& r, Reader& rd, Seam& s) {
  const toml::table& t = *rd.t;
  const std::string& sec = rd.sec;
  check_seam_keys(r, t, sec, s.type, {"start_mm", "end_mm", "base_normal", "wall_normal"});
  Vec3 a = Vec3::Zero(), b = Vec3::Zero(), n1 = Vec3::UnitZ(), n2 = Vec3::UnitY();
  if (!t.get("start_mm") || !t.get("end_mm")) {
    r.fail(&t, sec + ": a fillet needs start_mm and end_mm");
    return false;
  }
  rd.mm3("start_mm", a);
  rd.mm3("end_mm", b);
  rd.unit3("base_normal", n1);
  rd.unit3("wall_normal", n2);
  if (r.failed()) return false;
  if ((b - a).norm() < 1e-3) {
    r.fail(t.get("end_mm"), sec + ": the fillet is shorter than 1 mm");
    return false;
  }
  if (std::abs(n1.dot(n2)) > 0.99) {
    r.fail(t.get("wall_normal"), sec + ": base_normal and wall_normal are parallel");
    return false;
  }
  s.points = fillet_seam(a, b, n1, n2);
  return true;
}

/// A seam of points from a file (relative to dir). Fills s.points. False after a failure.
bool read_points_seam(TomlReader& r, Reader& rd, const std::string& dir, Seam& s) {
  const toml::table& t = *rd.t;
  const std::string& sec = rd.sec;
  check_seam_keys(r, t, sec, s.type, {"file"});
  std::string file;
  r.text(&t, sec, "file", file);
  if (file.empty()) {
    r.fail(&t, sec + ": a seam of type 'points' needs file = \"...\"");
    return false;
  }
  try {
    s.points = seam_from_file(arcsym::cell::detail::join_path(dir, file));
  } catch (const std::runtime_error& e) {
    r.fail(t.get("file"), e.what());
    return false;
  }
  return true;
}

/// The seam's curve by its type. Fills s.points. False after a failure that ends the seam's
/// reading (an unknown type among them).
bool read_seam_curve(TomlReader& r, Reader& rd, const std::string& dir, Seam& s) {
  if (s.type == "pipe-bride") {
    read_pipe_bride_seam(r, rd, s);
    return true;
  }
  if (s.type == "saddle") {
    read_saddle_seam(r, rd, s);
    return true;
  }
  if (s.type == "fillet") return read_fillet_seam(r, rd, s);
  if (s.type == "points") return read_points_seam(r, rd, dir, s);
  const toml::table& t = *rd.t;
  r.fail(t.get("type") ? t.get("type") : &t,
         rd.sec + ".type must be pipe-bride, saddle, fillet or points (got '" + s.type + "')");
  return false;
}

/// The seam's process: speed (required), torch angles, stick-out, bead, approach and retract,
/// the arc's start and end on the seam, wire feed, weave. Fills s. False after a failure that
/// ends the seam's reading.
bool read_seam_process(TomlReader& r, Reader& rd, Seam& s) {
  const toml::table& t = *rd.t;
  const std::string& sec = rd.sec;
  if (!t.get("speed_mm_s")) {
    r.fail(&t, sec + ": speed_mm_s (the travel speed) is required");
    return false;
  }
  rd.mm("speed_mm_s", s.speed, 0.1, 200.0);
  rd.deg("work_angle_deg", s.work_angle, 1.0, 90.0);
  rd.deg("travel_angle_deg", s.travel_angle, -89.0, 89.0);
  rd.mm("stick_out_mm", s.stick_out, 0.0, 50.0);
  rd.mm("bead_width_mm", s.bead_width, 0.5, 100.0);
  rd.mm("approach_mm", s.approach, 0.0, 500.0);
  rd.mm("retract_mm", s.retract, 0.0, 500.0);
  rd.mm("arc_start_mm", s.arc_start, 0.0, 1e6);
  rd.mm("arc_end_mm", s.arc_end, 0.0, 1e6);
  r.number(&t, sec, "wire_feed_m_min", s.wire_feed, 0.5, 30.0);
  if (const toml::node* w = t.get("weave")) {
    if (!w->as_table()) {
      r.fail(w, sec + ".weave must be a table");
      return false;
    }
    read_weave(r, *w->as_table(), sec + ".weave", s);
  }
  return true;
}

/// Checks the arc on the seam's curve (arc_end defaulting to its end): inside it, at least 1 mm
/// long, a weld duration the controller takes, a weave inside the bead. Reads s; fills
/// s.arc_end.
void check_seam_arc(TomlReader& r, const toml::table& t, const std::string& sec, Seam& s) {
  const double length = SeamCurve(s.points).length();
  if (s.arc_end < 0.0) s.arc_end = length;
  if (s.arc_end > length + 1e-6)
    return r.fail(t.get("arc_end_mm"), sec + ".arc_end_mm " + TomlReader::num(s.arc_end / kMm) +
                                           " lies beyond the seam's end at " +
                                           TomlReader::num(length / kMm) + " mm");
  if (!(s.arc_end - s.arc_start >= 1e-3))
    return r.fail(
        t.get("arc_start_mm") ? t.get("arc_start_mm") : &t,
        sec + ": the arc must start at least 1 mm before it ends (arc_start_mm < arc_end_mm)");
  try {
    check_path_duration((s.arc_end - s.arc_start) / s.speed,
                        sec + "'s weld at " + TomlReader::num(s.speed / kMm) + " mm/s");
  } catch (const std::runtime_error& e) {
    return r.fail(t.get("speed_mm_s"), e.what());
  }
  if (s.weave.pattern != WeavePattern::none && 2.0 * s.weave.amplitude > s.bead_width)
    return r.fail(t.get("weave"), sec +
                                      ".weave: " + TomlReader::num(2.0 * s.weave.amplitude / kMm) +
                                      " mm from side to side is wider than the bead_width_mm " +
                                      TomlReader::num(s.bead_width / kMm));
}

void read_seam(TomlReader& r, const toml::table& t, int index, const std::string& dir, Seam& s) {
  const std::string sec = "seam[" + std::to_string(index) + "]";
  s.line = line_of(t);
  s.name = "seam " + std::to_string(index + 1);
  r.text(&t, sec, "name", s.name);
  r.text(&t, sec, "type", s.type);
  if (r.failed()) return;
  Reader rd{r, &t, sec};
  if (!read_seam_curve(r, rd, dir, s)) return;
  if (!read_seam_process(r, rd, s)) return;
  if (r.failed()) return;
  check_seam_arc(r, t, sec, s);
}

/// Two seams whose arc segments run within 0.5 mm of each other for `shared` metres.
struct Overlap {
  std::size_t earlier = 0, later = 0;
  double shared = 0.0;
};

/// The first pair (in the order of the later seam, then of the earlier) whose arc segments run
/// within 0.5 mm of each other for more than `limit` [m]. Every arc segment is sampled every
/// 0.5 mm and the samples sorted by the 0.5 mm cube they lie in; a sample is compared with those
/// of its own and the 26 neighbouring cubes only, so the check costs O(n log n) in the samples
/// of all the seams together rather than O(n^2) for every pair of seams.
bool first_overlap(const std::vector<Seam>& seams, double limit, Overlap& found) {
  constexpr double kStep = 5e-4;
  using Cube = std::array<double, 3>;  // floor(p / kStep): exact in a double at any magnitude
  struct Sample {
    Cube cube;
    std::size_t seam;
    Vec3 p;
  };
  auto cube_of = [](const Vec3& p) {
    return Cube{std::floor(p.x() / kStep), std::floor(p.y() / kStep), std::floor(p.z() / kStep)};
  };
  std::vector<Sample> all;
  std::vector<std::size_t> first(seams.size() + 1, 0);  // seam k's samples in order, before sorting
  for (std::size_t k = 0; k < seams.size(); ++k) {
    first[k] = all.size();
    const SeamCurve c(seams[k].points);
    for (double s = seams[k].arc_start; s <= seams[k].arc_end + 1e-9; s += kStep) {
      const Vec3 p = c.at(s).p;
      all.push_back({cube_of(p), k, p});
    }
  }
  first[seams.size()] = all.size();
  std::vector<Sample> sorted = all;
  auto by_cube = [](const Sample& x, const Sample& y) { return x.cube < y.cube; };
  std::sort(sorted.begin(), sorted.end(), by_cube);
  std::vector<std::size_t> counted(seams.size(), SIZE_MAX);  // the sample that last counted seam i
  for (std::size_t j = 1; j < seams.size(); ++j) {
    std::vector<double> shared(j, 0.0);
    for (std::size_t n = first[j]; n < first[j + 1]; ++n) {
      const Cube& c = all[n].cube;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const Sample key{{c[0] + dx, c[1] + dy, c[2] + dz}, 0, Vec3::Zero()};
            const auto [lo, hi] = std::equal_range(sorted.begin(), sorted.end(), key, by_cube);
            for (auto it = lo; it != hi; ++it)
              if (it->seam < j && counted[it->seam] != n && (all[n].p - it->p).norm() < kStep) {
                counted[it->seam] = n;
                shared[it->seam] += kStep;
              }
          }
    }
    for (std::size_t i = 0; i < j; ++i)
      if (shared[i] > limit) {
        found = {i, j, shared[i]};
        return true;
      }
  }
  return false;
}

}  // namespace

bool is_program_file(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".toml") == 0;
}

WeldProgram read_program_file(const std::string& file) {
  std::string text;
  if (!arcsym::cell::detail::read_text_file(file, text))
    throw std::runtime_error(file + ": cannot open");
  toml::parse_result parsed;
  std::string error;
  if (!arcsym::cell::detail::parse_toml_text(text, file, parsed, error))
    throw std::runtime_error(error);
  const toml::table& root = parsed.table();
  TomlReader r(root, file);
  r.only_sections({"program", "seam"});
  WeldProgram p;
  p.file = file;
  if (const toml::table* t = r.section("program", {"name", "ramp_s", "approach_speed_mm_s",
                                                   "air_speed_fraction", "nominal_stick_out_mm"})) {
    Reader rd{r, t, "program"};
    r.text(t, "program", "name", p.name);
    r.number(t, "program", "ramp_s", p.ramp_s, 0.05, 10.0);
    rd.mm("approach_speed_mm_s", p.approach_speed, 1.0, 500.0);
    r.number(t, "program", "air_speed_fraction", p.air_fraction, 0.01, 0.8);
    rd.mm("nominal_stick_out_mm", p.nominal_stick_out, 0.0, 50.0);
  }
  const toml::node* seams = root.get("seam");
  const toml::array* list = seams ? seams->as_array() : nullptr;
  if (!r.failed() && (!list || list->empty()))
    r.fail(seams, "a program needs at least one [[seam]]");
  const std::string dir = arcsym::cell::detail::dir_of(file);
  for (std::size_t i = 0; list && i < list->size() && !r.failed(); ++i) {
    const toml::table* t = (*list)[i].as_table();
    if (!t) {
      r.fail(&(*list)[i], "seam must be a table ([[seam]])");
      break;
    }
    Seam s;
    read_seam(r, *t, static_cast<int>(i), dir, s);
    p.seams.push_back(std::move(s));
  }
  if (r.failed()) throw std::runtime_error(r.error());
  double welding = 0.0;
  for (const Seam& s : p.seams) welding += (s.arc_end - s.arc_start) / s.speed;
  check_path_duration(welding, file + ": the program's welds together");
  Overlap o;
  if (first_overlap(p.seams, 2e-3, o))
    throw std::runtime_error(
        file + ":" + std::to_string(p.seams[o.later].line) + ": seam " +
        std::to_string(o.later + 1) + " ('" + p.seams[o.later].name + "') welds over seam " +
        std::to_string(o.earlier + 1) + " ('" + p.seams[o.earlier].name + "') for " +
        TomlReader::num(std::round(o.shared / kMm)) + " mm (overlapping arc segments)");
  if (p.name.empty()) p.name = file;
  return p;
}

}  // namespace weldpath
