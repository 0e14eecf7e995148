/// \file
/// Typed reads out of a parsed TOML document for the project's input files (the cell file,
/// weldctl.toml, weld programs): every value is checked for type, finiteness and range, unknown
/// keys are errors, and the first problem is kept as "FILE:LINE: reason". toml++ is used
/// header-only without exceptions: a target that includes this links arcsym_toml, which sets
/// TOML_HEADER_ONLY=1 and TOML_EXCEPTIONS=0 for every file of it.
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

// toml++ 3.3.0 asserts on some malformed input before it reports it as a parse error (a key
// that starts with '=', as in "[=]": found by tests/fuzz/weldctl_toml), so a build with asserts
// on would abort on a bad file instead of naming its line: its asserts stay off, as with NDEBUG.
#define TOML_ASSERT(expr) static_assert(true)
#include <toml++/toml.h>

#include "arcsym/kinematics/angles.hpp"
#include "arcsym/kinematics/types.hpp"

namespace arcsym::cell::detail {

/// The line of the first non-ASCII byte that toml++ would read as a token (outside comments
/// and strings, or in the whitespace a line-ending backslash trims in a multi-line string), 0
/// if there is none. toml++ 3.3.0's whitespace test reaches __builtin_unreachable on code
/// points such as U+00A1 (found by tests/fuzz/weldctl_toml): undefined behaviour, so such a
/// file is refused before toml++ sees it. Non-ASCII text in comments and strings is fine.
inline int stray_non_ascii_line(std::string_view t) {
  enum class In { code, comment, basic, literal, ml_basic, ml_literal } in = In::code;
  int line = 1;
  bool trimming = false;  // after a line-ending backslash in a multi-line basic string
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    const bool non_ascii = static_cast<unsigned char>(c) >= 0x80;
    if (c == '\n') ++line;
    if (trimming) {
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
      if (non_ascii) return line;
      trimming = false;
    }
    switch (in) {
      case In::code:
        if (non_ascii) return line;
        if (c == '#') {
          in = In::comment;
        } else if (t.substr(i, 3) == "\"\"\"") {
          in = In::ml_basic;
          i += 2;
        } else if (t.substr(i, 3) == "'''") {
          in = In::ml_literal;
          i += 2;
        } else if (c == '"') {
          in = In::basic;
        } else if (c == '\'') {
          in = In::literal;
        }
        break;
      case In::comment:
      case In::basic:
      case In::literal:
        if (c == '\n')
          in = In::code;  // a string cannot span lines: toml++ reports it
        else if (in == In::basic && c == '\\' && i + 1 < t.size() && t[i + 1] != '\n')
          ++i;
        else if ((in == In::basic && c == '"') || (in == In::literal && c == '\''))
          in = In::code;
        break;
      case In::ml_basic:
        if (c == '\\') {
          std::size_t k = i + 1;
          while (k < t.size() && (t[k] == ' ' || t[k] == '\t' || t[k] == '\r')) ++k;
          if (k < t.size() && t[k] == '\n')
            trimming = true;
          else if (k == i + 1 && k < t.size())
            ++i;  // an escape: skip the escaped character
        } else if (t.substr(i, 3) == "\"\"\"") {
          in = In::code;
          i += 2;
        }
        break;
      case In::ml_literal:
        if (t.substr(i, 3) == "'''") {
          in = In::code;
          i += 2;
        }
        break;
    }
  }
  return 0;
}

class TomlReader {
 public:
  TomlReader(const toml::table& root, std::string source)
      : root_(root), source_(std::move(source)) {}

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& source() const { return source_; }
  const toml::table& root() const { return root_; }

  /// Keeps the first error only: later ones are often consequences of it. Without a node (a
  /// section that is missing altogether) the error names the file alone.
  void fail(const toml::node* at, const std::string& what) {
    if (failed()) return;
    error_ = at ? source_ + ":" + std::to_string(at->source().begin.line) + ": " + what
                : source_ + ": " + what;
  }

  /// Refuses top-level sections other than `known`.
  void only_sections(std::initializer_list<const char*> known) {
    const std::set<std::string> k(known.begin(), known.end());
    for (const auto& [key, v] : root_)
      if (!k.count(std::string(key.str())))
        fail(&v, "unknown section [" + std::string(key.str()) + "]");
  }

  /// Refuses keys of table t other than `keys`; `name` is how the table is named in messages.
  void only_keys(const toml::table& t, const std::string& name,
                 std::initializer_list<const char*> keys) {
    const std::set<std::string> known(keys.begin(), keys.end());
    for (const auto& [k, v] : t)
      if (!known.count(std::string(k.str())))
        fail(&v, "unknown key " + name + "." + std::string(k.str()));
  }

  /// The top-level table `name` with only `keys`, or nullptr when absent (or not a table).
  const toml::table* section(const char* name, std::initializer_list<const char*> keys) {
    const toml::node* n = root_.get(name);
    if (!n) return nullptr;
    const toml::table* t = n->as_table();
    if (!t) {
      fail(n, std::string("[") + name + "] must be a table");
      return nullptr;
    }
    only_keys(*t, name, keys);
    return t;
  }

  void number(const toml::table* t, const std::string& sec, const char* key, double& out, double lo,
              double hi) {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v)) return fail(n, sec + "." + key + " must be a number");
    if (*v < lo || *v > hi)
      return fail(n, sec + "." + key + " must be in [" + num(lo) + ", " + num(hi) + "] (got " +
                         num(*v) + ")");
    out = *v;
  }

  /// `key` in radians or `key_deg` in degrees (one of them), range given in radians. The degree
  /// value is converted as deg_to_rad (value * (pi / 180)), the way the built-in tables are
  /// written.
  void angle(const toml::table* t, const std::string& sec, const char* key, double& out, double lo,
             double hi) {
    if (!t) return;
    const std::string deg = std::string(key) + "_deg";
    const toml::node* nd = t->get(deg);
    if (nd && t->get(key)) return fail(nd, sec + ": give " + key + " or " + deg + ", not both");
    if (!nd) return number(t, sec, key, out, lo, hi);
    double d = 0.0;
    number(t, sec, deg.c_str(), d, lo / kRadPerDeg, hi / kRadPerDeg);
    if (!failed()) out = deg_to_rad(d);
  }

  template <typename Int>
  void integer(const toml::table* t, const std::string& sec, const char* key, Int& out, long lo,
               long hi) {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    const auto v = n->value<std::int64_t>();
    if (!v || !n->is_integer()) return fail(n, sec + "." + key + " must be an integer");
    if (*v < lo || *v > hi)
      return fail(n, sec + "." + key + " must be in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "] (got " + std::to_string(*v) + ")");
    out = static_cast<Int>(*v);
  }

  void text(const toml::table* t, const std::string& sec, const char* key, std::string& out) {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    const auto v = n->value<std::string>();
    if (!v) return fail(n, sec + "." + key + " must be a string");
    out = *v;
  }

  /// An array of exactly N numbers, each in [lo, hi].
  template <int N>
  void numbers(const toml::table* t, const std::string& sec, const char* key,
               Eigen::Matrix<double, N, 1>& out, double lo, double hi) {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->size() != static_cast<std::size_t>(N))
      return fail(n, sec + "." + key + " must be an array of " + std::to_string(N) + " numbers" +
                         (a ? " (it has " + std::to_string(a->size()) + ")" : ""));
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      const auto x = (*a)[static_cast<std::size_t>(i)].value<double>();
      if (!x || !std::isfinite(*x) || *x < lo || *x > hi)
        return fail(n, sec + "." + key + "[" + std::to_string(i) + "] must be a number in [" +
                           num(lo) + ", " + num(hi) + "]");
      v(i) = *x;
    }
    out = v;
  }

  /// `key` (radians) or `key_deg` (degrees) as an array of N angles.
  template <int N>
  void angles(const toml::table* t, const std::string& sec, const char* key,
              Eigen::Matrix<double, N, 1>& out, double lo, double hi) {
    if (!t) return;
    const std::string deg = std::string(key) + "_deg";
    const toml::node* nd = t->get(deg);
    if (nd && t->get(key)) return fail(nd, sec + ": give " + key + " or " + deg + ", not both");
    if (!nd) return numbers<N>(t, sec, key, out, lo, hi);
    Eigen::Matrix<double, N, 1> d;
    numbers<N>(t, sec, deg.c_str(), d, lo / kRadPerDeg, hi / kRadPerDeg);
    if (!failed())
      for (int i = 0; i < N; ++i) out(i) = deg_to_rad(d(i));
  }

  /// Whether t has `key` or `key_deg`.
  static bool has_angle(const toml::table* t, const char* key) {
    return t && (t->get(key) || t->get(std::string(key) + "_deg"));
  }

  static const toml::node* node(const toml::table* t, const char* key) {
    return t ? t->get(key) : nullptr;
  }

  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  const toml::table& root_;
  std::string source_;
  std::string error_;
};

/// Parses `text` (named `source` in messages) into `out`; false with `error` "SOURCE:LINE:
/// reason" when the text is not TOML, or holds a non-ASCII byte where toml++ 3.3.0 would read it
/// as a token (refused before toml++ sees it: stray_non_ascii_line). Every TOML file the project
/// reads from outside goes through here.
inline bool parse_toml_text(const std::string& text, const std::string& source,
                            toml::parse_result& out, std::string& error) {
  if (const int line = stray_non_ascii_line(text); line > 0) {
    error =
        source + ":" + std::to_string(line) + ": a non-ASCII character outside a comment or string";
    return false;
  }
  out = toml::parse(text, source);
  if (!out) {
    const toml::parse_error& e = out.error();
    error =
        source + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description());
    return false;
  }
  return true;
}

/// The text of a start-up file; false when it cannot be opened.
inline bool read_text_file(const std::string& path, std::string& text) {
  std::ifstream f(path);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  text = ss.str();
  return true;
}

/// The directory of a file's path ("." for a bare name): where its relative paths start.
inline std::string dir_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

/// `file` taken relative to `dir` unless it is absolute.
inline std::string join_path(const std::string& dir, const std::string& file) {
  if (!file.empty() && file[0] == '/') return file;
  return dir.empty() || dir == "." ? file : dir + "/" + file;
}

}  // namespace arcsym::cell::detail
