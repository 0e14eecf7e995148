#include "weldctl_bus.hpp"

#include <cstdio>
#include <span>

#include <linux/can/error.h>

#include "arcsym/hal/bus_load.hpp"
#include "arcsym/hal/clock.hpp"

namespace arcsym::firmware::app {

hal::canopen::MasterConfig master_config(const WeldctlConfig& c) {
  return cell_configs(c).master;
}

bool check_bus_load(const WeldctlConfig& c) {
  if (c.bus.interface == "sim") {
    std::printf("weldctl: bus: in-process simulated drives (no CAN, no bus load)\n");
    return true;
  }
  // The master's own traffic model: the cell's PDO lengths, SYNC, every heartbeat.
  const hal::canopen::MasterConfig m = master_config(c);
  const hal::BusLoadConfig lc = hal::canopen::bus_load_config(m);
  hal::FrameClass classes[hal::canopen::kMaxTrafficClasses];
  const std::size_t n = hal::canopen::master_traffic(m, classes);
  const hal::BusLoad load = hal::compute_bus_load(lc, std::span<const hal::FrameClass>(classes, n));
  char text[512];
  hal::format_bus_load(lc, load, text, sizeof text);
  std::printf("weldctl: bus %s: %s\n", c.bus.interface.c_str(), text);
  return load.acceptable;
}

void describe_bus_error(char* out, std::size_t size, std::uint32_t error_class) {
  if (error_class == 0)
    std::snprintf(out, size, " (the CAN transport failed)");
  else
    std::snprintf(out, size, " (CAN error frame%s, class 0x%03x)",
                  (error_class & CAN_ERR_BUSOFF) ? ": bus-off" : "", error_class);
}

bool open_drive_bus(const WeldctlConfig& cfg, WeldctlBus& out, char* error, std::size_t size) {
  if (cfg.bus.interface == "sim") {
    // The cell's drives simulated: its encoders, node ids, home and speeds.
    out.sim_config = cell_configs(cfg).sim;
    out.sim = std::make_unique<hal::sim::SimDriveBus>(out.sim_config);
    out.bus = out.sim.get();
    return true;
  }
  out.can = std::make_unique<hal::socketcan::SocketCanDriveBus>();
  const hal::socketcan::OpenStatus os =
      out.can->open(cfg.bus.interface.c_str(), master_config(cfg));
  if (os != hal::socketcan::OpenStatus::Ok) {
    std::snprintf(error, size, "cannot open CAN interface %s: %s", cfg.bus.interface.c_str(),
                  hal::socketcan::to_string(os));
    return false;
  }
  out.bus = &out.can->master();
  return true;
}

}  // namespace arcsym::firmware::app
