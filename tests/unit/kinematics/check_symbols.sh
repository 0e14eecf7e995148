#!/usr/bin/env bash
# Fails when a static library has undefined references to heap or exception functions.
set -euo pipefail
lib=$1
forbidden='^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|operator new|operator delete|__cxa_throw|__cxa_allocate_exception|__cxa_guard_acquire|_Unwind_Resume)\b'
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
