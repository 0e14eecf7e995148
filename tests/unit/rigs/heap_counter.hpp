// Counts the heap allocations a piece of code makes, for the tests that prove a path allocates
// nothing. Linking heap_counter.cpp replaces the process's allocation functions: operator new
// and new[] in every build, malloc, calloc and realloc outside sanitizer builds (ASan owns
// them there). Each allocation counts once, on the threads that have counting on.
#pragma once

namespace arcsym::testing {

/// Counting on or off for the calling thread (off when a thread starts).
void count_heap(bool on);

/// Allocations counted since the last reset, on every thread.
long heap_allocations();

/// The count back to zero.
void reset_heap_allocations();

/// Whether malloc, calloc and realloc are counted too (false in sanitizer builds, where only
/// operator new is).
bool heap_counts_malloc();

/// Counting on the calling thread for the lifetime of the object.
class CountingHeap {
 public:
  CountingHeap() { count_heap(true); }
  ~CountingHeap() { count_heap(false); }
  CountingHeap(const CountingHeap&) = delete;
  CountingHeap& operator=(const CountingHeap&) = delete;
};

}  // namespace arcsym::testing
