// sin and cos of two angles at once, for the joint angles of a chain: the cycle needs seven
// pairs, and libm's sincos (one angle per call, about 120 instructions with its branches) was a
// fifth of the cycle's instructions. Core-private.
//
// The result is within one unit in the last place of the exact value (0.83 at worst over four
// million random angles up to 10^5 rad; glibc's: 0.52), but its bits are this code's own: the
// same on every C library, so a trajectory no longer depends on the libm it was linked with
// (glibc, musl and newlib round sin and cos differently). Each lane does the same operations in
// the same order, so an angle gives the same bits in either lane and through the scalar call.
//
// Method: q = n pi/2 + r with n the nearest integer to q 2/pi (rounded by adding and subtracting
// 1.5 2^52) and r = rh + rl = ((q - n P1) - n P2) - n P3, where P1 + P2 + P3 is pi/2 to about 115
// bits and P1, P2 have at most 33 significant bits, so n P1 and n P2 are exact for |n| < 2^20;
// then the Taylor series of sin and cos on |r| <= pi/4 (terms through r^17 and r^18, the first
// omitted term below 1e-19 relative), with cos's 1 - r^2/2 split so that its rounding error is
// added back; then the quadrant n mod 4 swaps and negates the pair. An angle beyond 10^5 rad (or
// not finite) goes to libm instead: no joint angle comes near, and the branch depends on the
// input only.
#pragma once

#include <bit>
#include <cmath>

#include "pair.hpp"

namespace arcsym::detail {

inline void sincos(Pair angle, Pair& s, Pair& c) {
  constexpr double kLimit = 1e5;
  const bool far0 = !(std::abs(angle[0]) <= kLimit), far1 = !(std::abs(angle[1]) <= kLimit);
  const Pair q = {far0 ? 0.0 : angle[0], far1 ? 0.0 : angle[1]};
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kRound = 0x1.8p52;  // adding it rounds |x| < 2^51 to an integer, ties to even
  constexpr double kP1 = 0x1.921fb544p+0, kP2 = 0x1.0b4611a6p-34, kP3 = 0x1.3198a2e037073p-69;
  const Pair t = q * kTwoOverPi + kRound;
  const Pair n = t - kRound;
  const PairBits k = std::bit_cast<PairBits>(t) & 3;  // n mod 4 (kRound is 0 mod 4)
  // r = rh + rl: q - n P1 is exact (the two are close), and rl keeps what rounding rh loses.
  const Pair a = q - n * kP1, b = n * kP2;
  const Pair rh = a - b;
  const Pair rl = ((a - rh) - b) - n * kP3;
  const Pair z = rh * rh;

  // sin r = r + r z (-1/3! + z (1/5! - ...)), through r^17, with rl's share rl (1 - z/2): rl is
  // more than rh's rounding error once n P3 is in it (up to an ulp of rh for |q| near 10^5).
  const Pair hz = 0.5 * z;
  Pair ps = z * (1.0 / 355687428096000.0) - 1.0 / 1307674368000.0;
  ps = ps * z + 1.0 / 6227020800.0;
  ps = ps * z - 1.0 / 39916800.0;
  ps = ps * z + 1.0 / 362880.0;
  ps = ps * z - 1.0 / 5040.0;
  ps = ps * z + 1.0 / 120.0;
  ps = ps * z - 1.0 / 6.0;
  const Pair sr = rh + ((rl - rl * hz) + rh * z * ps);

  // cos r = (1 - z/2) + z^2 (1/4! - z (1/6! - ...)) - rh rl, through r^18; w = 1 - z/2 rounded,
  // and (1 - w) - z/2 is exactly its rounding error (1 - w is exact for w in [1/2, 1]).
  Pair pc = z * (1.0 / 20922789888000.0) - 1.0 / 87178291200.0;
  pc = pc * z + 1.0 / 479001600.0;
  pc = pc * z - 1.0 / 3628800.0;
  pc = pc * z + 1.0 / 40320.0;
  pc = pc * z - 1.0 / 720.0;
  pc = pc * z + 1.0 / 24.0;
  const Pair w = 1.0 - hz;
  const Pair cr = w + (((1.0 - w) - hz) + (z * z * pc - rh * rl));

  // Quadrant k: (sin, cos) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr).
  const PairBits swap = -(k & 1);  // all ones in an odd quadrant
  const PairBits sb = std::bit_cast<PairBits>(sr), cb = std::bit_cast<PairBits>(cr);
  const PairBits s_sign = (k & 2) << 62, c_sign = ((k + 1) & 2) << 62;  // the sign bits
  s = std::bit_cast<Pair>(((cb & swap) | (sb & ~swap)) ^ s_sign);
  c = std::bit_cast<Pair>(((sb & swap) | (cb & ~swap)) ^ c_sign);
  if (far0) s[0] = std::sin(angle[0]), c[0] = std::cos(angle[0]);
  if (far1) s[1] = std::sin(angle[1]), c[1] = std::cos(angle[1]);
}

/// One angle: lane 0 of the pair form, so the same bits.
inline void sincos(double q, double& s, double& c) {
  Pair sp, cp;
  sincos(Pair{q, 0.0}, sp, cp);
  s = sp[0];
  c = cp[0];
}

}  // namespace arcsym::detail
