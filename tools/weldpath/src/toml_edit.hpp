// Edits one key of a TOML file as a person would, line by line, so the file's comments and
// layout stay: weldpath config writes a weldctl.toml from the shipped one this way. Values are
// TOML literals as they are to appear ("\"mean\"", "[0.1, 0.2, 0.3]", "5"). For flat files of
// [section] tables and `key = value` lines (weldctl.toml's form); not a TOML parser: the result
// is for weldctl's reader to judge.
#pragma once

#include <string>

namespace weldpath {

/// `key = value` in [section]: the key's line there gets the new value (its indentation and
/// trailing comment kept); else a commented-out `# key = ...` line there is replaced; else the
/// line is added after the section's last line, or with a new [section] at the end of the text.
std::string toml_set(const std::string& text, const std::string& section, const std::string& key,
                     const std::string& value);

/// The text without [section]'s `key = ...` line (unchanged when there is none).
std::string toml_unset(const std::string& text, const std::string& section, const std::string& key);

/// A double as a TOML number: the shortest text that reads back as the same double.
std::string toml_number(double v);

}  // namespace weldpath
