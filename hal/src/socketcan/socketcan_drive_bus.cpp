#include "arcsym/hal/socketcan/socketcan_drive_bus.hpp"

namespace arcsym::hal::socketcan {

OpenStatus SocketCanDriveBus::open(const char* iface, const canopen::MasterConfig& cfg) {
  // The drives and the power source: every node the master talks to answers through the filter.
  constexpr std::size_t kNodes = kAxes + 1;
  std::uint8_t nodes[kNodes];
  std::size_t count = 0;
  for (std::size_t i = 0; i < kAxes; ++i)
    if ((cfg.axis_mask >> i) & 1u) nodes[count++] = cfg.node_ids[i];
  if (cfg.power_source_node != 0) nodes[count++] = cfg.power_source_node;
  can_filter filters[4 * kNodes];
  const std::size_t nf =
      master_filters(std::span<const std::uint8_t>(nodes, count), filters, 4 * kNodes);
  const OpenStatus s =
      transport_.open(iface, std::span<const can_filter>(filters, nf), kMasterErrorMask);
  if (s == OpenStatus::Ok) master_.emplace(transport_, clock_, cfg);
  return s;
}

}  // namespace arcsym::hal::socketcan
