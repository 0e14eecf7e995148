/// \file
/// The real-time set-up of a command-line tool's process, as DESIGN.md asks: memory locked,
/// SCHED_FIFO. Without the privilege the tool warns and goes on at normal priority (a test
/// machine, a container). weldctl's own set-up, per thread and with its report, is
/// firmware/realtime_setup.hpp.
#pragma once

namespace arcsym::tools {

/// Locks current and future pages and moves the calling process to SCHED_FIFO at priority;
/// each refusal is one warning line "PROGRAM: warning: ..." on stderr. True when SCHED_FIFO was
/// granted.
bool request_realtime(const char* program, int priority);

}  // namespace arcsym::tools
