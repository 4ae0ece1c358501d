// An exact in-sphere test in fixed-width integers, for CGAL's Delaunay (delaunay.cpp).
//
// Why: points sampled densely from a smooth surface are nearly cospherical in every small
// neighbourhood, so CGAL's floating-point filters fail on most in-sphere tests of their
// Delaunay, and its exact fallback (Mpzf, arbitrary precision) took three quarters of the
// tetrahedralisation's time on a 100k-point sphere. Every double is an integer times a power
// of two; scaled to the smallest such power among the five points, the four differences to
// the last point are integers, and for points close together they fit in 62 bits. The
// determinant of the lifted differences is then a polynomial of degree 5 in them and fits in
// 320 bits, so it is computed here exactly in five 64-bit limbs, with no allocation. Points
// whose coordinates span too many binary orders of magnitude (a coordinate near zero beside
// large ones) do not fit, and the caller falls back to CGAL's exact arithmetic: this is an
// exact shortcut, never an approximation, and a test checks it against CGAL's Mpzf
// predicate on near-cospherical, exactly cospherical and wide-ranging points.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>

namespace carcase::fixed {

// A signed integer below 2^190 in magnitude: hi 2^64 + lo.
struct I192 {
  uint64_t lo;
  __int128 hi;
};

// a b for |a| < 2^63 and |b| < 2^127.
inline I192 times(int64_t a, __int128 b) {
  const auto low = static_cast<__int128>(a) * static_cast<__int128>(static_cast<uint64_t>(b));
  const auto high = static_cast<__int128>(a) * static_cast<int64_t>(b >> 64);
  return {static_cast<uint64_t>(low), (low >> 64) + high};
}

inline I192 plus(I192 x, I192 y) {
  const uint64_t lo = x.lo + y.lo;
  return {lo, x.hi + y.hi + (lo < x.lo)};
}

inline I192 negated(I192 x) { return {0 - x.lo, -x.hi - (x.lo != 0)}; }

// The 3x3 determinant of rows (a, b, c) of integers below 2^62: below 2^189 in magnitude,
// since each 2x2 minor is below 2^125.
inline I192 det3(const int64_t a[3], const int64_t b[3], const int64_t c[3]) {
  auto cross = [](int64_t p, int64_t q, int64_t r, int64_t s) {
    return static_cast<__int128>(p) * q - static_cast<__int128>(r) * s;
  };
  return plus(plus(times(a[0], cross(b[1], c[2], b[2], c[1])),
                   times(-a[1], cross(b[0], c[2], b[2], c[0]))),
              times(a[2], cross(b[0], c[1], b[1], c[0])));
}

// Five limbs, least significant first, in two's complement: every sum below stays under
// 2^319 in magnitude, so the top bit is the sign.
struct I320 {
  uint64_t w[5] = {0, 0, 0, 0, 0};
};

// acc + l m, for 0 <= l < 2^127 and |l m| < 2^318: the product of l and m sign-extended to
// five limbs, taken modulo 2^320 (exact, since it fits), without a branch.
inline void add_product(I320& acc, unsigned __int128 l, I192 m) {
  const auto h = static_cast<unsigned __int128>(m.hi);
  const uint64_t fill = static_cast<uint64_t>(m.hi >> 127);
  const uint64_t mw[5] = {m.lo, static_cast<uint64_t>(h), static_cast<uint64_t>(h >> 64), fill,
                          fill};
  const uint64_t lw[2] = {static_cast<uint64_t>(l), static_cast<uint64_t>(l >> 64)};
  uint64_t p[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 2; ++i) {
    unsigned __int128 carry = 0;
    for (int j = 0; i + j < 5; ++j) {
      carry += static_cast<unsigned __int128>(lw[i]) * mw[j] + p[i + j];
      p[i + j] = static_cast<uint64_t>(carry);
      carry >>= 64;
    }
  }
  unsigned __int128 carry = 0;
  for (int k = 0; k < 5; ++k) {
    carry += static_cast<unsigned __int128>(acc.w[k]) + p[k];
    acc.w[k] = static_cast<uint64_t>(carry);
    carry >>= 64;
  }
}

// Coordinates below this many binary orders of magnitude of the largest become integers of
// at most 126 bits, so their differences fit in an __int128.
constexpr int kSpan = 126;
// Differences must fit in 62 bits for the determinant's bound to hold.
constexpr int kDifferenceBits = 62;

// The sign (-1, 0, 1) of CGAL's side_of_oriented_sphereC3 for p, q, r, s, t: the
// determinant of the rows p - t, r - t, q - t, s - t, each lifted by its squared length.
// None when the coordinates do not fit the fixed width.
inline std::optional<int> side_of_oriented_sphere(const double p[3], const double q[3],
                                                  const double r[3], const double s[3],
                                                  const double t[3]) {
  const double* pts[5] = {p, r, q, s, t};  // CGAL's row order, then the translation
  // Each coordinate as m 2^e with m odd (or 0), read from its bits: libm's frexp and the
  // conversion of a double to __int128 are calls, and cost more than the determinant.
  int64_t mant[5][3];
  int expo[5][3];
  int lsb = INT32_MAX, top = INT32_MIN;
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 3; ++k) {
      uint64_t bits;
      std::memcpy(&bits, &pts[i][k], sizeof bits);
      const int biased = static_cast<int>((bits >> 52) & 0x7ff);
      uint64_t m = bits & ((uint64_t{1} << 52) - 1);
      if (biased == 0x7ff) return std::nullopt;  // infinite or NaN
      if (biased != 0) m |= uint64_t{1} << 52;
      int e = (biased == 0 ? 1 : biased) - 1075;  // subnormals share the least exponent
      if (m == 0) {
        mant[i][k] = 0;
        expo[i][k] = 0;
        continue;
      }
      const int zeros = __builtin_ctzll(m);
      m >>= zeros;
      e += zeros;
      mant[i][k] = (bits >> 63) ? -static_cast<int64_t>(m) : static_cast<int64_t>(m);
      expo[i][k] = e;
      lsb = e < lsb ? e : lsb;
      const int high = e + 64 - __builtin_clzll(m);  // |x| < 2^high
      top = high > top ? high : top;
    }
  if (lsb == INT32_MAX) return 0;  // all five points at the origin
  if (top - lsb > kSpan) return std::nullopt;
  // Integers exactly: x 2^-lsb is m shifted left, below 2^kSpan. The magnitude is shifted,
  // since shifting a negative number left is undefined in C++17.
  __int128 scaled[5][3];
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 3; ++k) {
      const int64_t m = mant[i][k];
      const __int128 magnitude = m == 0 ? 0 : static_cast<__int128>(m < 0 ? -m : m)
                                                  << (expo[i][k] - lsb);
      scaled[i][k] = m < 0 ? -magnitude : magnitude;
    }
  int64_t d[4][3];
  constexpr __int128 limit = static_cast<__int128>(1) << kDifferenceBits;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      const __int128 v = scaled[i][k] - scaled[4][k];
      if (v >= limit || v <= -limit) return std::nullopt;
      d[i][k] = static_cast<int64_t>(v);
    }
  // Expanded along the lifted column: the sum over rows i (from 0) of (-1)^(i+1) lift_i
  // minor_i, with lift < 2^126 and |minor| < 2^189, so every term is below 2^315 and the
  // sum below 2^317.
  I320 det;
  for (int i = 0; i < 4; ++i) {
    unsigned __int128 lift = 0;
    for (int k = 0; k < 3; ++k) lift += static_cast<__int128>(d[i][k]) * d[i][k];
    const int64_t* rest[3];
    for (int j = 0, n = 0; j < 4; ++j)
      if (j != i) rest[n++] = d[j];
    const I192 minor = det3(rest[0], rest[1], rest[2]);
    add_product(det, lift, i % 2 == 0 ? negated(minor) : minor);
  }
  if (det.w[4] >> 63) return -1;
  return (det.w[0] | det.w[1] | det.w[2] | det.w[3] | det.w[4]) != 0 ? 1 : 0;
}

}  // namespace carcase::fixed
