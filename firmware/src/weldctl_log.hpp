/// \file
/// weldctl's text out of the cycle's rings: a log record as its stderr line, a trace record as
/// a row of the --record CSV. Called by the logger thread, never by the cycle.
#pragma once

#include <cstdio>

#include "arcsym/firmware/log_ring.hpp"
#include "arcsym/firmware/trace_ring.hpp"

namespace arcsym::firmware::app {

/// The record's line on stderr, its time from the cycle number and the period dt [s].
void print_log(const LogRecord& r, double dt);

/// The record as one row of the --record CSV (columns as in weldpath's trajectory.csv).
void write_trace(FILE* f, const TraceRecord& r, double dt);

}  // namespace arcsym::firmware::app
