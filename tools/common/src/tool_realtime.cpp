#include "arcsym/tools/tool_realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace arcsym::tools {

bool request_realtime(const char* program, int priority) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    std::fprintf(stderr, "%s: warning: mlockall: %s\n", program, std::strerror(errno));
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) == 0) return true;
  std::fprintf(stderr, "%s: warning: SCHED_FIFO %d not permitted (%s); normal priority\n", program,
               priority, std::strerror(errno));
  return false;
}

}  // namespace arcsym::tools
