#include "cell_option.hpp"

#include <stdexcept>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/hal/joint_encoder.hpp"
#include "arcsym/urdf/urdf_chain.hpp"

namespace weldpath {

void add_cell_option(CLI::App* command, std::string& cell_file) {
  command->add_option("--cell", cell_file,
                      "cell file: robot, torch, drives (default: the built-in Puma 560 cell)");
}

arcsym::cell::Cell load_cell(const std::string& cell_file) {
  if (cell_file.empty()) return arcsym::cell::puma560_cell();
  arcsym::cell::CellResult r =
      arcsym::cell::load_cell_file(cell_file, &arcsym::urdf::read_urdf_chain);
  if (!r.ok) throw std::runtime_error(r.error);
  return std::move(r.cell);
}

arcsym::Vec7 home_seed(const arcsym::cell::Cell& cell) {
  arcsym::Vec7 s;
  s.head<6>() = cell.home;
  s(6) = 0.0;
  return s;
}

arcsym::Vec7 as_read_from_drives(const arcsym::cell::Cell& cell, const arcsym::Vec7& joints) {
  arcsym::Vec7 out = joints;
  for (std::size_t i = 0; i < 6; ++i) {
    const arcsym::hal::JointEncoder& e = cell.drives[i].encoder;
    const int j = static_cast<int>(i);
    out(j) = arcsym::hal::counts_to_joint(e, arcsym::hal::joint_to_counts(e, joints(j)).counts);
  }
  return out;
}

}  // namespace weldpath
