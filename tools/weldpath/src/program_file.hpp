// Reads a weld program file (TOML, docs/programs.md) into a WeldProgram: every value checked for
// type and range, unknown keys refused, the seams' geometry built and their arc segments checked
// against each other. Errors are one line "FILE:LINE: reason".
#pragma once

#include <string>

#include "weld_program.hpp"

namespace weldpath {

/// Whether a path argument names a program file (ends in .toml).
bool is_program_file(const std::string& path);

/// Throws std::runtime_error "FILE:LINE: reason".
WeldProgram read_program_file(const std::string& file);

}  // namespace weldpath
