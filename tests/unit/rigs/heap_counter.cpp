// The replacements behind heap_counter.hpp. operator new takes its memory from glibc's own
// entry point where malloc is replaced too, so that one new counts once, not twice.
#include "heap_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
thread_local bool t_counting = false;
std::atomic<long> g_allocations{0};

void note() {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
namespace {
void* raw_malloc(std::size_t n) {
  return std::malloc(n);
}
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);

void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  note();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
}
namespace {
void* raw_malloc(std::size_t n) {
  return __libc_malloc(n);
}
}  // namespace
#endif

void* operator new(std::size_t n) {
  note();
  if (void* p = raw_malloc(n ? n : 1)) return p;
  std::abort();  // out of memory in a test: nothing to recover
}
void* operator new[](std::size_t n) {
  return ::operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace arcsym::testing {

void count_heap(bool on) {
  t_counting = on;
}
long heap_allocations() {
  return g_allocations.load();
}
void reset_heap_allocations() {
  g_allocations.store(0);
}
bool heap_counts_malloc() {
#if defined(__SANITIZE_ADDRESS__)
  return false;
#else
  return true;
#endif
}

}  // namespace arcsym::testing
