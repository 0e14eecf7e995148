#include "config_command.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "arcsym/cell/toml_reader.hpp"
#include "arcsym/firmware/config_file.hpp"
#include "arcsym/kinematics/controller.hpp"
#include "arcsym/urdf/urdf_chain.hpp"
#include "cli_values.hpp"
#include "toml_edit.hpp"

namespace weldpath {

namespace {

std::string list_of(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i > 0 ? ", " : "") + toml_number(v[i]);
  return s + "]";
}

/// "section.key" -> section, key; throws naming `option` when there is no dot.
void split_key(const std::string& dotted, const std::string& option, std::string& section,
               std::string& key) {
  const std::size_t dot = dotted.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == dotted.size())
    throw std::runtime_error(option + " wants SECTION.KEY (e.g. bus.interface), not '" + dotted +
                             "'");
  section = dotted.substr(0, dot);
  key = dotted.substr(dot + 1);
}

std::string read_file(const std::string& path) {
  std::string text;
  if (!arcsym::cell::detail::read_text_file(path, text))
    throw std::runtime_error(path + ": cannot open");
  return text;
}

}  // namespace

void add_config_command(CLI::App& app, ConfigArgs& a) {
  CLI::App* s = app.add_subcommand(
      "config", "write a weldctl.toml for a cell and a placement from a template, comments kept");
  s->add_option("--from", a.from, "the template, e.g. firmware/config/weldctl.toml")->required();
  s->add_option("--out", a.out, "the file to write (default: standard output)");
  s->add_option("--cell", a.cell,
                "[cell] file: the cell file as weldctl will read it (relative: to the output's "
                "directory)");
  s->add_option("--placement", a.placement,
                "[placement]: x,y,z,yaw[,roll,pitch] [m, rad], or a placement.json of weldpath "
                "place (its theta_Lambda becomes theta_bar for the mean strategy)");
  s->add_option("--strategy", a.strategy, "[controller] strategy: none, mid or mean");
  s->add_option("--theta-bar", a.theta_bar, "[controller] theta_bar: six joint values [rad]");
  s->add_option("--k-null", a.k_null, "[controller] k_null");
  s->add_option("--set", a.set, "SECTION.KEY=VALUE, the value a TOML literal (repeatable)");
  s->add_option("--unset", a.unset, "SECTION.KEY: drop the key, weldctl's default applies");
}

int run_config(const ConfigArgs& a) {
  std::string text = read_file(a.from);
  if (!a.cell.empty()) text = toml_set(text, "cell", "file", "\"" + a.cell + "\"");
  PlacementArg placement;
  if (!a.placement.empty()) {
    placement = parse_placement_arg(a.placement);
    const auto& v = placement.values;
    text = toml_set(text, "placement", "xyz", list_of(v.data(), 3));
    text = toml_set(text, "placement", "yaw", toml_number(v[3]));
    text = toml_set(text, "placement", "roll", toml_number(v[4]));
    text = toml_set(text, "placement", "pitch", toml_number(v[5]));
  }
  if (!a.strategy.empty()) {
    arcsym::Strategy s{};
    if (!arcsym::parse_strategy(a.strategy, s))
      throw std::runtime_error("--strategy must be none, mid or mean, not '" + a.strategy + "'");
    text = toml_set(text, "controller", "strategy", "\"" + a.strategy + "\"");
  }
  if (!a.k_null.empty())
    text = toml_set(text, "controller", "k_null",
                    toml_number(parse_numbers(a.k_null, 1, "--k-null")[0]));
  for (const std::string& u : a.unset) {
    std::string section, key;
    split_key(u, "--unset", section, key);
    text = toml_unset(text, section, key);
  }
  for (const std::string& kv : a.set) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos)
      throw std::runtime_error("--set wants SECTION.KEY=VALUE, not '" + kv + "'");
    std::string section, key;
    split_key(kv.substr(0, eq), "--set", section, key);
    text = toml_set(text, section, key, kv.substr(eq + 1));
  }
  // theta_bar last: given, or the placement's theta_Lambda when the result runs the mean-joint
  // strategy (a theta_bar judged for another placement would be wrong for this one).
  const std::string name = a.out.empty() ? "weldctl.toml" : a.out;
  using arcsym::firmware::parse_config;
  if (!a.theta_bar.empty()) {
    const arcsym::Vec6 t = parse_vec6(a.theta_bar, "--theta-bar");
    text = toml_set(text, "controller", "theta_bar", list_of(t.data(), 6));
  } else if (placement.theta_lambda) {
    const arcsym::firmware::ConfigResult before =
        parse_config(text, name, &arcsym::urdf::read_urdf_chain);
    const bool mean = !a.strategy.empty() ? a.strategy == "mean"
                                          : before.ok && before.config.controller.strategy ==
                                                             arcsym::Strategy::mean;
    if (mean)
      text = toml_set(text, "controller", "theta_bar", list_of(placement.theta_lambda->data(), 6));
  }
  const arcsym::firmware::ConfigResult r = parse_config(text, name, &arcsym::urdf::read_urdf_chain);
  if (!r.ok) throw std::runtime_error("the result would not be read by weldctl: " + r.error);
  if (a.out.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return 0;
  }
  std::ofstream f(a.out);
  if (!f || !(f << text)) throw std::runtime_error("cannot write " + a.out);
  std::fprintf(stderr, "config: wrote %s (strategy %s, cell %s)\n", a.out.c_str(),
               std::string(arcsym::strategy_name(r.config.controller.strategy)).c_str(),
               r.config.cell.name.c_str());
  return 0;
}

}  // namespace weldpath
