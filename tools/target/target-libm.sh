# Sourced by the host-side scripts whose offline prediction must be the target's run bit for bit
# (the demo, the weldctl target tests). glibc's libm picks its sin, cos, exp, ... by the CPU it
# runs on: the FMA variants where the CPU has AVX2 and FMA, the baseline ones elsewhere, and the
# two round differently in the last bit. The target's emulated CPU (qemu's default model under
# TCG) has neither, so the target computes with the baseline variants; this makes the host's
# weldpath (its prediction and the samples it plans and sends) take the same ones. Measured on
# the demo's weld: 7.1e-15 rad between prediction and execution without it, 0 with it.
# shellcheck shell=bash
export GLIBC_TUNABLES="${GLIBC_TUNABLES:+$GLIBC_TUNABLES:}glibc.cpu.hwcaps=-AVX2,-FMA"
