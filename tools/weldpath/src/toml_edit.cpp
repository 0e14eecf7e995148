#include "toml_edit.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace weldpath {

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

std::size_t first_non_blank(const std::string& s) {
  const std::size_t i = s.find_first_not_of(" \t");
  return i == std::string::npos ? s.size() : i;
}

/// The table a header line opens ("" when the line is not a header).
std::string header_of(const std::string& line) {
  const std::size_t i = first_non_blank(line);
  if (i >= line.size() || line[i] != '[') return "";
  const std::size_t close = line.find(']', i);
  if (close == std::string::npos) return "";
  std::string name = line.substr(i + 1, close - i - 1);
  const std::size_t a = name.find_first_not_of(" \t"), b = name.find_last_not_of(" \t");
  return a == std::string::npos ? "" : name.substr(a, b - a + 1);
}

/// Where `key`'s value starts on `line` if the line (or, with `commented`, the line after its
/// '#') sets `key`; npos otherwise.
std::size_t value_start(const std::string& line, const std::string& key, bool commented) {
  std::size_t i = first_non_blank(line);
  if (commented) {
    if (i >= line.size() || line[i] != '#') return std::string::npos;
    i = line.find_first_not_of(" \t", i + 1);
    if (i == std::string::npos) return std::string::npos;
  }
  if (line.compare(i, key.size(), key) != 0) return std::string::npos;
  i = line.find_first_not_of(" \t", i + key.size());
  if (i == std::string::npos || line[i] != '=') return std::string::npos;
  const std::size_t v = line.find_first_not_of(" \t", i + 1);
  return v == std::string::npos ? line.size() : v;
}

/// Where a trailing comment starts after the value at `from` (a '#' outside quotes), or npos.
std::size_t comment_start(const std::string& line, std::size_t from) {
  char quote = 0;
  for (std::size_t i = from; i < line.size(); ++i) {
    const char c = line[i];
    if (quote != 0) {
      if (c == '\\' && quote == '"') {
        ++i;
      } else if (c == quote) {
        quote = 0;
      }
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return i;
    }
  }
  return std::string::npos;
}

/// [first, last) of the lines of [section] after its header; first == npos without one.
void section_range(const std::vector<std::string>& lines, const std::string& section,
                   std::size_t& first, std::size_t& last) {
  first = last = std::string::npos;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string h = header_of(lines[i]);
    if (h.empty()) continue;
    if (first != std::string::npos) {
      last = i;
      return;
    }
    if (h == section) first = i + 1;
  }
  if (first != std::string::npos) last = lines.size();
}

std::string with_value(const std::string& line, std::size_t at, const std::string& key,
                       const std::string& value, bool keep_comment) {
  const std::string indent = line.substr(0, first_non_blank(line));
  std::string out = indent + key + " = " + value;
  const std::size_t c = keep_comment ? comment_start(line, at) : std::string::npos;
  if (c != std::string::npos) {
    // The comment stays in its column where the new value leaves room.
    out += c > out.size() + 1 ? std::string(c - out.size(), ' ') : std::string("  ");
    out += line.substr(c);
  }
  return out;
}

}  // namespace

std::string toml_set(const std::string& text, const std::string& section, const std::string& key,
                     const std::string& value) {
  std::vector<std::string> lines = lines_of(text);
  std::size_t first = 0, last = 0;
  section_range(lines, section, first, last);
  if (first == std::string::npos) {
    if (!lines.empty() && !lines.back().empty()) lines.push_back("");
    lines.push_back("[" + section + "]");
    lines.push_back(key + " = " + value);
    return joined(lines);
  }
  for (std::size_t i = first; i < last; ++i)
    if (const std::size_t at = value_start(lines[i], key, false); at != std::string::npos) {
      lines[i] = with_value(lines[i], at, key, value, true);
      return joined(lines);
    }
  for (std::size_t i = first; i < last; ++i)
    if (const std::size_t at = value_start(lines[i], key, true); at != std::string::npos) {
      // A commented-out example's own comment described the example: not kept.
      lines[i] = with_value(lines[i], at, key, value, false);
      return joined(lines);
    }
  std::size_t end = last;
  while (end > first && lines[end - 1].find_first_not_of(" \t") == std::string::npos) --end;
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(end), key + " = " + value);
  return joined(lines);
}

std::string toml_unset(const std::string& text, const std::string& section,
                       const std::string& key) {
  std::vector<std::string> lines = lines_of(text);
  std::size_t first = 0, last = 0;
  section_range(lines, section, first, last);
  if (first == std::string::npos) return text;
  for (std::size_t i = first; i < last; ++i)
    if (value_start(lines[i], key, false) != std::string::npos) {
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
      return joined(lines);
    }
  return text;
}

std::string toml_number(double v) {
  if (!std::isfinite(v)) throw std::runtime_error("not a finite number");
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace weldpath
