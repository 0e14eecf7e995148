#include "turn_report.hpp"

#include <algorithm>
#include <cstdio>

#include "arcsym/kinematics/angles.hpp"

namespace weldpath {

namespace {

std::string format(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace

std::string turns_text(int turns) {
  return std::to_string(turns) + (turns == 1 ? " turn" : " turns");
}

std::string turns_of_text(int turns, double period_s, double ramp_s) {
  // %g: no trailing zeros (14 s, not 14.000000 s), six significant digits.
  return turns_text(turns) + format(" of %g s, ", period_s) +
         (ramp_s > 0.0 ? format("ramps %g s", ramp_s) : std::string("no ramps"));
}

std::string turn_line(std::size_t turn, const TurnFigures& f) {
  const std::string margin =
      format("closest to a joint limit %.2f deg%s", arcsym::rad_to_deg(f.min_margin_rad),
             f.limits_respected ? "" : " (LIMIT MARGIN EXCEEDED)");
  if (turn <= 1)
    return format(
        "turn 1 (start-up, from the start pose into the weld's repeating motion) "
        "ends %.3g rad from where it began; %s",
        f.cyclic_error_rad, margin.c_str());
  if (f.ends_at_rest && f.cyclic_error_rad >= kRepeatTolerance_rad)
    return format(
        "turn %zu ends at rest after the stop ramp, %.3g rad from where turn %zu ended "
        "(the slow-down, not a drift); %s",
        turn, f.cyclic_error_rad, turn - 1, margin.c_str());
  if (f.cyclic_error_rad < kRepeatTolerance_rad)
    return format("turn %zu ends where turn %zu ended, to %.2g rad; %s", turn, turn - 1,
                  f.cyclic_error_rad, margin.c_str());
  return format("turn %zu ends %.3g rad away from where turn %zu ended (not repeating yet); %s",
                turn, f.cyclic_error_rad, turn - 1, margin.c_str());
}

std::string repeat_line(const std::vector<TurnFigures>& all) {
  // A last turn that ends with the stop ramp is not judged (see the header).
  const bool stop_turn = all.size() > 1 && all.back().ends_at_rest;
  const std::vector<TurnFigures> turns(all.begin(), all.end() - (stop_turn ? 1 : 0));
  const std::string stop =
      stop_turn ? format("; turn %zu ends with the stop ramp", all.size()) : std::string();
  if (turns.size() < 2)
    return "no full-speed turn after the start-up to compare (run " +
           std::to_string(stop_turn ? 3 : 2) + " turns or more)" + stop;
  double worst = 0.0;
  std::size_t from = 0;  // the first turn from which every later one repeats
  for (std::size_t j = turns.size(); j-- > 1;) {
    if (turns[j].cyclic_error_rad >= kRepeatTolerance_rad) break;
    worst = std::max(worst, turns[j].cyclic_error_rad);
    from = j + 1;
  }
  if (from == 0)
    return format("the weld does not repeat: turn %zu ends %.3g rad from where turn %zu ended",
                  turns.size(), turns.back().cyclic_error_rad, turns.size() - 1) +
           stop;
  const bool several = from < turns.size();
  return format(
             "the weld repeats from turn %zu on: turn%s %zu%s%s end%s where the one before "
             "ended, to %.2g rad at worst",
             from, several ? "s" : "", from, several ? "-" : "",
             several ? std::to_string(turns.size()).c_str() : "", several ? "" : "s", worst) +
         stop;
}

}  // namespace weldpath
