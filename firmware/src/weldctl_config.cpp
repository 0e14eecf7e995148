#include "arcsym/firmware/weldctl_config.hpp"

namespace arcsym::firmware {

cell::CellConfigs cell_configs(const WeldctlConfig& c) {
  cell::BusSettings bus;
  bus.timing = c.bus.timing;
  bus.kind = c.bus.interface.rfind("vcan", 0) == 0 ? hal::BusKind::Vcan : hal::BusKind::Classical;
  bus.power_source_node = c.power_source.node;
  return cell::derive_configs(c.cell, c.controller, bus);
}

ControllerConfig controller_config(const WeldctlConfig& c) {
  return cell_configs(c).controller;
}

}  // namespace arcsym::firmware
