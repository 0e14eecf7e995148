/// \file
/// The start-up steps of a hard-timed thread: lock memory, prefault the stack, pin to a CPU,
/// ask for SCHED_FIFO. Each reports what it got; refusal (no privilege) is a warning, not an
/// error, so weldctl runs on a development host too.
/// Part of the weldctl program (not an installed library): thread and memory set-up before the
/// cycle; refusals are reported, never thrown.
#pragma once

#include <cstddef>

namespace arcsym::firmware {

/// What the real-time set-up got and what it was refused (it falls back with a warning).
struct RealtimeReport {
  bool memory_locked = false;  ///< mlockall succeeded
  bool pinned = false;         ///< the thread is pinned to its CPU
  bool fifo = false;           ///< the thread runs SCHED_FIFO
  int priority = 0;            ///< the SCHED_FIFO priority obtained
  char message[256] = {};      ///< what was refused and why, one line
};

/// Locks current and future pages (mlockall) and touches `stack_bytes` of stack.
void lock_memory(RealtimeReport& r, std::size_t stack_bytes);

/// For the calling thread and the threads it creates afterwards: every online CPU but `cpu`,
/// so the non-real-time threads (intake, log writer) stay off the cycle's CPU. No effect with
/// cpu < 0 or a single CPU.
void keep_off_cpu(int cpu);

/// For the calling thread: pin to `cpu` (-1: leave), then SCHED_FIFO at `priority`.
void make_thread_realtime(RealtimeReport& r, int cpu, int priority);

}  // namespace arcsym::firmware
