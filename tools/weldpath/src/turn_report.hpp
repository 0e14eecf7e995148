// The turn-by-turn lines of a weld report, in a welder's words: does each turn end where the
// previous one ended (the weld repeats), and how close did it come to a joint limit. Shared by
// `weldpath simulate` (the prediction) and `weldpath compare` (the executed run).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace weldpath {

/// One turn's figures as the report needs them.
struct TurnFigures {
  double cyclic_error_rad = 0.0;  ///< max over joints 1-6 of |theta(end) - theta(start)|
  double min_margin_rad = 0.0;    ///< closest approach to a joint limit in the turn
  bool limits_respected = true;
  bool ends_at_rest = false;  ///< the turn ends with the run's stop ramp (the run's last turn)
};

/// A turn counts as repeating the previous one when it ends this close to where that one ended
/// (the cyclic bound `weldpath place` demands from the second turn on).
inline constexpr double kRepeatTolerance_rad = 1e-6;

/// "turn 2 ends where turn 1 ended, to 1.5e-07 rad; closest to a joint limit 14.02 deg" (turn
/// 1 is the start-up: from the start pose into the weld's repeating motion). `turn` is 1-based.
std::string turn_line(std::size_t turn, const TurnFigures& f);

/// One line over all turns: "the weld repeats from turn 2 on: turns 2-3 end where the one
/// before ended, to 1.5e-07 rad at worst", or why it does not. A last turn that ends at rest
/// (the stop ramp) is named, not judged: slowing down changes where the self-motion ends.
std::string repeat_line(const std::vector<TurnFigures>& turns);

/// A count of turns as a person writes it: "1 turn", "4 turns".
std::string turns_text(int turns);

/// A run of turns for titles and reports, numbers as a person writes them: "4 turns of 14 s,
/// ramps 1 s", "1 turn of 280 s, no ramps", "2 turns of 0.25 s, ramps 0.125 s".
std::string turns_of_text(int turns, double period_s, double ramp_s);

}  // namespace weldpath
