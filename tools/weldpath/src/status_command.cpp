#include "status_command.hpp"

#include <cstdio>
#include <stdexcept>

#include "arcsym/kinematics/angles.hpp"

#include "client.hpp"
#include "controller_cell.hpp"

namespace weldpath {

namespace fw = arcsym::firmware;

namespace {

void row(const char* label, const std::array<double, 6>& v) {
  std::printf("  %-20s", label);
  for (double x : v) std::printf(" %8.2f", arcsym::rad_to_deg(x));
  std::printf("\n");
}

void cycle_line(const fw::ControllerStatus& s) {
  std::printf(
      "  cycles %llu, overruns %llu, wake-up latency p50/p99/max %.1f/%.1f/%.1f us, "
      "compute p50/max %.1f/%.1f us\n",
      static_cast<unsigned long long>(s.stats.cycles),
      static_cast<unsigned long long>(s.stats.overruns), s.stats.latency_p50_ns * 1e-3,
      s.stats.latency_p99_ns * 1e-3, s.stats.latency_max_ns * 1e-3, s.stats.compute_p50_ns * 1e-3,
      s.stats.compute_max_ns * 1e-3);
  std::printf("  heap allocations during the run: %llu, ring underruns %llu\n",
              static_cast<unsigned long long>(s.heap_allocations),
              static_cast<unsigned long long>(s.ring_underruns));
}

void fault_line(const fw::ControllerStatus& s) {
  if (s.fault_node != 0)
    std::printf("  fault: node %u, EMCY code 0x%04X\n", s.fault_node, s.fault_code);
}

}  // namespace

void print_status(const std::string& peer, const fw::protocol::StatusMessage& m) {
  const fw::ControllerStatus& s = m.status;
  std::printf("weldctl at %s: %s (last stop: %s); intake %s, %u samples validated, credit %u\n",
              peer.c_str(), fw::to_string(s.state), fw::to_string(s.last_stop),
              fw::protocol::to_string(m.intake), m.validated, m.credit);
  fault_line(s);
  std::printf("  path %u/%u\n", s.path_index, s.path_length);
  row("joints [deg]", s.theta);
  row("feedback [deg]", s.actual);
  row("limit margins [deg]", s.margin);
  std::printf(
      "  virtual joint %.2f deg; tip error %.2e m (max %.2e m), axis error %.2e rad, "
      "rcond %.3g\n",
      arcsym::rad_to_deg(s.virtual_joint), s.position_error_m, s.max_position_error_m,
      s.axis_error_rad, s.rcond);
  cycle_line(s);
}

void print_run_end(const fw::protocol::StatusMessage& m) {
  const fw::ControllerStatus& s = m.status;
  const bool ok = s.last_stop == fw::StopReason::path_complete;
  std::printf("run %s: %s, %u of %u samples; controller %s\n", ok ? "complete" : "ENDED",
              fw::to_string(s.last_stop), s.path_index, s.path_length, fw::to_string(s.state));
  fault_line(s);
  std::printf("  max tip error %.3g m\n", s.max_position_error_m);
  const bool arc_stop = s.last_stop == fw::StopReason::arc_not_established ||
                        s.last_stop == fw::StopReason::arc_lost ||
                        s.last_stop == fw::StopReason::arc_fault;
  if (s.arcs_established > 0 || s.arc_hold_cycles > 0 || arc_stop)
    std::printf("  arc: %u established; the torch waited %u cycles for the power source\n",
                s.arcs_established, s.arc_hold_cycles);
  row("limit margins [deg]", s.margin);
  cycle_line(s);
}

void add_status_command(CLI::App& app, StatusArgs& a) {
  CLI::App* s =
      app.add_subcommand("status", "print weldctl's state, joints, margins and cycle statistics");
  s->add_option("--to", a.to, "weldctl's intake, HOST:PORT")->capture_default_str();
  s->add_option("--key", a.key,
                "the intake's key file (weldctl's server.key_file), for an authenticated intake");
  s->add_option("--cell", a.cell,
                "a cell file: refused (exit 1) unless it is the cell weldctl runs");
}

int run_status(const StatusArgs& a) {
  IntakeClient c(a.to, 5000, a.key);
  const fw::protocol::HelloAck hello = c.hello();
  if (!a.cell.empty()) controller_cell(c, hello, a.cell);
  c.send_payload(fw::protocol::MsgType::status_req, nullptr, 0);
  const Frame f = c.reply(5000);
  if (f.type == fw::protocol::MsgType::error)
    throw std::runtime_error(describe(f.as<fw::protocol::Error>()));
  if (f.type != fw::protocol::MsgType::status)
    throw std::runtime_error("expected STATUS from weldctl");
  print_status(a.to, f.as<fw::protocol::StatusMessage>());
  std::printf("  cell %s\n", cell_label(hello.cell_name.data(), hello.cell_digest).c_str());
  return 0;
}

}  // namespace weldpath
