#include "arcsym/firmware/cycle_loop.hpp"

#include "arcsym/hal/clock.hpp"

namespace arcsym::firmware {

CycleExchange::CycleExchange(hal::DriveBus& bus, WeldController& controller)
    : bus_(bus), ctl_(controller) {
  hold_commanded();
}

void CycleExchange::hold_commanded() {
  for (std::size_t i = 0; i < hal::kAxes; ++i) targets_[i] = ctl_.status().theta[i];
}

TickOutput CycleExchange::step(std::int64_t now_ns) {
  hal::CycleFeedback fb;
  const hal::BusStatus bs = bus_.cycle(targets_, fb);
  hal::FaultEvent ev;
  bool have = bus_.next_fault(ev);
  if (bs == hal::BusStatus::TransportError && !bus_failed_) {
    bus_failed_ = true;
    ev = transport_failure_event(now_ns);  // the controller's bus_error, naming no drive
    have = true;
  }
  const TickOutput out = ctl_.tick(fb, have ? &ev : nullptr);
  if (out.quick_stop) bus_.quick_stop();
  bus_.set_arc(out.arc);
  targets_ = out.targets;
  return out;
}

CycleLoop::CycleLoop(hal::DriveBus& bus, WeldController& controller, StatusBoard& board,
                     std::int64_t period_ns, TraceRing* trace)
    : ctl_(controller),
      exchange_(bus, controller),
      board_(board),
      period_ns_(period_ns),
      trace_(trace) {}

void CycleLoop::run(const std::atomic<bool>& quit, std::uint64_t max_cycles) {
  exchange_.hold_commanded();  // the controller was enabled after construction
  const std::uint64_t heap_at_start = g_heap_calls.load(std::memory_order_relaxed);
  std::int64_t deadline = hal::monotonic_now_ns();
  while (!quit.load(std::memory_order_relaxed) &&
         (max_cycles == 0 || timing_.cycles < max_cycles)) {
    deadline += period_ns_;
    // An absolute deadline; a signal's early wake-up sleeps again towards it (bounded).
    hal::sleep_until_monotonic_ns(deadline);
    const std::int64_t woke = hal::monotonic_now_ns();

    exchange_.step(woke);

    const std::int64_t done = hal::monotonic_now_ns();
    timing_.latency.record(woke - deadline);
    timing_.compute.record(done - woke);
    timing_.latency.scan_step(80);
    timing_.compute.scan_step(80);
    ++timing_.cycles;
    if (done > deadline + period_ns_) {
      // Overrun: the next release has passed already. Skip the releases that are gone (as
      // cyclictest does) instead of running them back to back, which would report one stall
      // as hundreds of late cycles and send the drives a burst of targets.
      ++timing_.overruns;
      const std::int64_t missed = (done - deadline) / period_ns_;
      timing_.missed_releases += static_cast<std::uint64_t>(missed);
      deadline += missed * period_ns_;
    }

    ControllerStatus& st = ctl_.status();
    st.stats.cycles = timing_.cycles;
    st.stats.overruns = timing_.overruns;
    st.stats.latency_p50_ns = timing_.latency.live_p50_ns();
    st.stats.latency_p99_ns = timing_.latency.live_p99_ns();
    st.stats.latency_max_ns = saturate_ns32(timing_.latency.max_ns());
    st.stats.compute_p50_ns = timing_.compute.live_p50_ns();
    st.stats.compute_max_ns = saturate_ns32(timing_.compute.max_ns());
    heap_during_ = g_heap_calls.load(std::memory_order_relaxed) - heap_at_start;
    st.heap_allocations = heap_during_;
    board_.publish(st);
    // Trace from the first run on, the holds after it included (the drives' final positions).
    tracing_ = tracing_ || st.state != ControllerState::idle;
    if (trace_ && tracing_)
      trace_->push(
          {timing_.cycles, st.state, st.path_index, st.theta, st.virtual_joint, st.actual});
  }
}

}  // namespace arcsym::firmware
