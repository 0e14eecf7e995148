#include "weldctl_log.hpp"

#include "arcsym/firmware/arc_sequence.hpp"
#include "weldctl_bus.hpp"

namespace arcsym::firmware::app {

void print_log(const LogRecord& r, double dt) {
  const double t = static_cast<double>(r.cycle) * dt;
  switch (r.kind) {
    case LogKind::state_change:
      std::fprintf(stderr, "weldctl: [%9.3f s] state %s -> %s\n", t,
                   to_string(static_cast<ControllerState>(r.a)),
                   to_string(static_cast<ControllerState>(r.b)));
      break;
    case LogKind::stop: {
      const auto why = static_cast<StopReason>(r.a);
      char detail[80] = "";
      if (why == StopReason::bus_error)
        describe_bus_error(detail, sizeof detail, r.code);
      else if (r.b != 0xFF && r.b != 0)
        std::snprintf(detail, sizeof detail, " (node %u, code 0x%04x)", r.b, r.code);
      std::fprintf(stderr, "weldctl: [%9.3f s] stop: %s%s%s\n", t, to_string(why), detail,
                   r.phase == RunPhase::approach ? " during the approach" : "");
      break;
    }
    case LogKind::drive_fault:
      std::fprintf(stderr, "weldctl: [%9.3f s] drive fault: node %u code 0x%04x\n", t, r.a, r.code);
      break;
    case LogKind::path_started:
      std::fprintf(stderr, "weldctl: [%9.3f s] path started (%u samples%s)\n", t, r.code,
                   r.code ? "" : ", streamed");
      break;
    case LogKind::path_done:
      std::fprintf(stderr, "weldctl: [%9.3f s] path complete: %u samples, max tip error %.3g m\n",
                   t, r.code, r.value);
      break;
    case LogKind::arc:
      std::fprintf(stderr, "weldctl: [%9.3f s] arc: %s -> %s at sample %u, %.0f A\n", t,
                   to_string(static_cast<ArcState>(r.b)), to_string(static_cast<ArcState>(r.a)),
                   r.code, r.value);
      break;
    case LogKind::command_refused:
      std::fprintf(stderr, "weldctl: [%9.3f s] command %u refused in state %s\n", t, r.a,
                   to_string(static_cast<ControllerState>(r.b)));
      break;
  }
}

void write_trace(FILE* f, const TraceRecord& r, double dt) {
  // Columns 2-8 as in weldpath's trajectory.csv; %.17g carries every bit of a double.
  std::fprintf(f, "%.6f", static_cast<double>(r.cycle) * dt);
  for (double v : r.theta) std::fprintf(f, ",%.17g", v);
  std::fprintf(f, ",%.17g", r.virtual_joint);
  for (double v : r.actual) std::fprintf(f, ",%.17g", v);
  std::fprintf(f, ",%u,%s\n", r.path_index, to_string(r.state));
}

}  // namespace arcsym::firmware::app
