// wide_int.h - 128-bit integers from two 64-bit words, for compilers without __int128
// (every 32-bit target: armhf, i686, riscv32, Cortex-M). fixed.h uses the compiler's
// __int128 where it has one and these types elsewhere (or when DEM_NO_INT128 is
// defined, which is how x86-64 tests this path: the fixed goldens through it, and
// host_tests/test_wide_int.cpp against __int128 bit for bit).
//
// Only what fixed.h needs, with __int128's semantics: arithmetic modulo 2^128 (+, -,
// *, unary -), shifts by 0 .. 127 (>> of WideI is arithmetic), &, |, ^, comparisons
// (signed for WideI), explicit conversions to and from 64-bit integers (truncating and
// sign-extending as for __int128) and between WideU and WideI (modular). No division:
// fixed.h divides 128 by 64 bits with its own long division. The full 64 x 64 product is
// built from 32 x 32 -> 64 bit ones (and the wrap-around terms are 64 x 64 -> 64), so
// where the CPU multiplies 32 x 32 -> 64 (umull on ARMv7-M and armhf, mul on i686) no
// libgcc helper is called; ARMv6-M or RV32 without M call the compiler's multiply.
#ifndef DEM_WIDE_INT_H
#define DEM_WIDE_INT_H

#include <stdint.h>

namespace dem {
namespace wide {

// The full 128-bit product of two 64-bit numbers, as (hi, lo).
constexpr void mul_64x64(uint64_t a, uint64_t b, uint64_t* hi, uint64_t* lo) {
  const uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
  const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);  // < 3 2^32
  *lo = (mid << 32) | (p00 & 0xffffffffu);
  *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

struct WideU {
  uint64_t lo, hi;

  WideU() = default;
  // From every integer type, implicit as unsigned __int128 converts: unsigned types
  // zero-extend, signed ones sign-extend (-1 -> all ones). One constructor per type, so
  // no call is ambiguous on any data model (int64_t is long or long long).
  constexpr WideU(unsigned v) : lo(v), hi(0) {}                              // NOLINT
  constexpr WideU(unsigned long v) : lo(v), hi(0) {}                         // NOLINT
  constexpr WideU(unsigned long long v) : lo(v), hi(0) {}                    // NOLINT
  constexpr WideU(int v) : lo(static_cast<uint64_t>(static_cast<int64_t>(v))), hi(v < 0 ? ~uint64_t(0) : 0) {}  // NOLINT
  constexpr WideU(long v) : lo(static_cast<uint64_t>(static_cast<int64_t>(v))), hi(v < 0 ? ~uint64_t(0) : 0) {}  // NOLINT
  constexpr WideU(long long v) : lo(static_cast<uint64_t>(v)), hi(v < 0 ? ~uint64_t(0) : 0) {}  // NOLINT
  constexpr WideU(uint64_t h, uint64_t l) : lo(l), hi(h) {}
  constexpr explicit operator uint64_t() const { return lo; }
  constexpr explicit operator int64_t() const { return static_cast<int64_t>(lo); }
  constexpr explicit operator bool() const { return (lo | hi) != 0; }

  friend constexpr WideU operator+(WideU a, WideU b) {
    const uint64_t low = a.lo + b.lo;
    return WideU(a.hi + b.hi + (low < a.lo), low);
  }
  friend constexpr WideU operator-(WideU a, WideU b) { return WideU(a.hi - b.hi - (a.lo < b.lo), a.lo - b.lo); }
  friend constexpr WideU operator-(WideU a) { return WideU(0) - a; }
  friend constexpr WideU operator*(WideU a, WideU b) {
    uint64_t high = 0, low = 0;
    mul_64x64(a.lo, b.lo, &high, &low);
    return WideU(high + a.lo * b.hi + a.hi * b.lo, low);  // modulo 2^128
  }
  friend constexpr WideU operator<<(WideU a, int s) {
    if (s == 0) return a;
    if (s >= 64) return WideU(a.lo << (s - 64), 0);
    return WideU((a.hi << s) | (a.lo >> (64 - s)), a.lo << s);
  }
  friend constexpr WideU operator>>(WideU a, int s) {
    if (s == 0) return a;
    if (s >= 64) return WideU(0, a.hi >> (s - 64));
    return WideU(a.hi >> s, (a.lo >> s) | (a.hi << (64 - s)));
  }
  friend constexpr WideU operator&(WideU a, WideU b) { return WideU(a.hi & b.hi, a.lo & b.lo); }
  friend constexpr WideU operator|(WideU a, WideU b) { return WideU(a.hi | b.hi, a.lo | b.lo); }
  friend constexpr WideU operator^(WideU a, WideU b) { return WideU(a.hi ^ b.hi, a.lo ^ b.lo); }
  friend constexpr bool operator==(WideU a, WideU b) { return a.hi == b.hi && a.lo == b.lo; }
  friend constexpr bool operator!=(WideU a, WideU b) { return !(a == b); }
  friend constexpr bool operator<(WideU a, WideU b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }
  friend constexpr bool operator>(WideU a, WideU b) { return b < a; }
  friend constexpr bool operator<=(WideU a, WideU b) { return !(b < a); }
  friend constexpr bool operator>=(WideU a, WideU b) { return !(a < b); }
};

struct WideI {
  uint64_t lo;
  int64_t hi;

  WideI() = default;
  // From every integer type, implicit as __int128 converts: signed types sign-extend,
  // unsigned ones zero-extend (2^63 stays +2^63).
  constexpr WideI(int v) : lo(static_cast<uint64_t>(static_cast<int64_t>(v))), hi(v < 0 ? -1 : 0) {}  // NOLINT
  constexpr WideI(long v) : lo(static_cast<uint64_t>(static_cast<int64_t>(v))), hi(v < 0 ? -1 : 0) {}  // NOLINT
  constexpr WideI(long long v) : lo(static_cast<uint64_t>(v)), hi(v < 0 ? -1 : 0) {}  // NOLINT
  constexpr WideI(unsigned v) : lo(v), hi(0) {}                               // NOLINT
  constexpr WideI(unsigned long v) : lo(v), hi(0) {}                          // NOLINT
  constexpr WideI(unsigned long long v) : lo(v), hi(0) {}                     // NOLINT
  constexpr explicit WideI(WideU u) : lo(u.lo), hi(static_cast<int64_t>(u.hi)) {}  // modular
  constexpr explicit operator WideU() const { return u(); }
  constexpr explicit operator uint64_t() const { return lo; }
  constexpr explicit operator int64_t() const { return static_cast<int64_t>(lo); }

  constexpr WideU u() const { return WideU(static_cast<uint64_t>(hi), lo); }
  friend constexpr WideI operator+(WideI a, WideI b) { return WideI(a.u() + b.u()); }
  friend constexpr WideI operator-(WideI a, WideI b) { return WideI(a.u() - b.u()); }
  friend constexpr WideI operator-(WideI a) { return WideI(WideU(0) - a.u()); }
  friend constexpr WideI operator*(WideI a, WideI b) { return WideI(a.u() * b.u()); }  // the low 128 bits
  friend constexpr WideI operator<<(WideI a, int s) { return WideI(a.u() << s); }
  friend constexpr WideI operator>>(WideI a, int s) {  // arithmetic
    if (s == 0) return a;
    if (s >= 64) return WideI(WideU(static_cast<uint64_t>(a.hi < 0 ? -1 : 0), static_cast<uint64_t>(a.hi >> (s - 64))));
    return WideI(WideU(static_cast<uint64_t>(a.hi >> s), (a.lo >> s) | (static_cast<uint64_t>(a.hi) << (64 - s))));
  }
  friend constexpr WideI operator&(WideI a, WideI b) { return WideI(a.u() & b.u()); }
  friend constexpr WideI operator|(WideI a, WideI b) { return WideI(a.u() | b.u()); }
  friend constexpr WideI operator^(WideI a, WideI b) { return WideI(a.u() ^ b.u()); }
  friend constexpr bool operator==(WideI a, WideI b) { return a.hi == b.hi && a.lo == b.lo; }
  friend constexpr bool operator!=(WideI a, WideI b) { return !(a == b); }
  friend constexpr bool operator<(WideI a, WideI b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }
  friend constexpr bool operator>(WideI a, WideI b) { return b < a; }
  friend constexpr bool operator<=(WideI a, WideI b) { return !(b < a); }
  friend constexpr bool operator>=(WideI a, WideI b) { return !(a < b); }
};

}  // namespace wide
}  // namespace dem

#endif
