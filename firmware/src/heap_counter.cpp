// Process-wide heap accounting for weldctl: the link wraps malloc, calloc and realloc
// (-Wl,--wrap=...), so every call from the program, libstdc++'s operator new included, passes
// here. The cycle reports the count taken since it started; it must stay zero.
#include <atomic>
#include <cstddef>
#include <cstdint>

extern "C" {
void* __real_malloc(std::size_t n);
void* __real_calloc(std::size_t n, std::size_t m);
void* __real_realloc(void* p, std::size_t n);
}

namespace arcsym::firmware {
std::atomic<std::uint64_t> g_heap_calls{0};
}

extern "C" void* __wrap_malloc(std::size_t n) {
  arcsym::firmware::g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}
extern "C" void* __wrap_calloc(std::size_t n, std::size_t m) {
  arcsym::firmware::g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real_calloc(n, m);
}
extern "C" void* __wrap_realloc(void* p, std::size_t n) {
  arcsym::firmware::g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real_realloc(p, n);
}
