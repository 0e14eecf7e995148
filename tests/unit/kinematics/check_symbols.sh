#!/usr/bin/env bash
# Fails when a static library has undefined references to heap or exception functions: the C
# allocators (every variant), operator new/delete (all overloads), the C++ ABI's __cxa_* (throw,
# catch, guards, exception allocation), libstdc++'s std::__throw_* helpers (what .at(), a
# std::vector or std::string pull in), the unwinder and the exception personality.
set -euo pipefail
lib=$1
forbidden='^(malloc|calloc|realloc|reallocarray|free|aligned_alloc|posix_memalign|memalign|valloc|pvalloc|strdup|strndup|operator new|operator delete|__cxa_|std::__throw_|__gxx_personality|_Unwind_)'
undefined=$(nm -C --undefined-only "$lib" | awk 'NF >= 2 && $1 == "U" { $1 = ""; sub(/^ /, ""); print }' | sort -u)
[ -n "$undefined" ] || { echo "no undefined symbols read from $lib: nm failed?"; exit 1; }
bad=$(printf '%s\n' "$undefined" | grep -E "$forbidden" || true)
if [ -n "$bad" ]; then
  echo "$lib references forbidden symbols:"
  printf '  %s\n' "$bad"
  exit 1
fi
echo "$lib: $(printf '%s\n' "$undefined" | wc -l) undefined symbols, none for heap or exceptions:"
printf '%s\n' "$undefined" | grep -v '^arcsym::' | sed 's/^/  /'
