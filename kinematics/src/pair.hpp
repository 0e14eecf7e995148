// Two doubles in one SSE2 register (GCC's vector extension, which clang also reads): the core
// uses it where two independent computations do the same operations, so each lane's result is
// the bits the scalar code would give. Core-private.
#pragma once

namespace arcsym::detail {

using Pair = double __attribute__((vector_size(16)));
using PairBits =
    unsigned long long __attribute__((vector_size(16)));  // a Pair's bits, lane by lane

}  // namespace arcsym::detail
