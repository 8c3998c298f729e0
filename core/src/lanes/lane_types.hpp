// Lane types for the batch kernel (issue 16, item 3): W samples of one controller in the lanes of
// a vector register. One type per width, each in the translation unit compiled for its ISA:
//   Lanes8  AVX-512F (__m512d, mask registers)       lanes_w8.cpp   -mavx512f -mfma
//   Lanes4  AVX2     (__m256d, vector masks)          lanes_w4.cpp   -mavx2 -mfma
//   Lanes1  scalar   (double, bool)                   lanes_w1.cpp   -mfma / lanes_w1_nofma.cpp
// Every type offers the same operations with the same IEEE semantics lane by lane: + − × ÷ and
// sqrt are correctly rounded in every width, min/max are written as selects (a < b ? b : a, as
// std::max and Eigen's cwiseMax), |x| clears the sign bit (std::fabs), and branches are per-lane selects. No operation is contracted
// (the lane sources are compiled with -ffp-contract=off) and sin/cos/exp come from SLEEF's finz
// functions, which give the same bits in every width on a CPU with FMA. So a lane's result does not
// depend on the width, its neighbours in the batch or the ISA (tests/test_lanes.cpp checks it).
#pragma once

#include <cstring>

#if SASMC_LANE_W > 1
#include <immintrin.h>
#endif
// sleef.h declares its FMA functions (purecfma) only when it sees FP_FAST_FMA or AVX2; the W = 1
// kernel calls them without being compiled for FMA itself (lanes.cpp runs it only on an FMA CPU).
#if SASMC_LANE_W == 1 && SASMC_LANE_FMA && !defined(FP_FAST_FMA)
#define FP_FAST_FMA
#endif
#include <sleef.h>

// Internal linkage: each lane translation unit has its own copy (no ODR clash between widths).
namespace sasmc::lanes {
namespace {

#if SASMC_LANE_W == 16
// Two AVX-512 registers per value: two batches of 8 interleaved, so that the out-of-order core has
// independent work while one waits on a division, square root or sin/cos (the loop is a chain of
// them). Per lane the same operations as Lanes8.
struct Lanes16 {
  static constexpr int W = 16;
  using M = __mmask16;
  __m512d lo, hi;
  static Lanes16 set1(double x) noexcept { return {_mm512_set1_pd(x), _mm512_set1_pd(x)}; }
  static Lanes16 load(const double* p) noexcept { return {_mm512_loadu_pd(p), _mm512_loadu_pd(p + 8)}; }
  void store(double* p) const noexcept { _mm512_storeu_pd(p, lo); _mm512_storeu_pd(p + 8, hi); }
  friend Lanes16 operator+(Lanes16 a, Lanes16 b) noexcept { return {_mm512_add_pd(a.lo, b.lo), _mm512_add_pd(a.hi, b.hi)}; }
  friend Lanes16 operator-(Lanes16 a, Lanes16 b) noexcept { return {_mm512_sub_pd(a.lo, b.lo), _mm512_sub_pd(a.hi, b.hi)}; }
  friend Lanes16 operator*(Lanes16 a, Lanes16 b) noexcept { return {_mm512_mul_pd(a.lo, b.lo), _mm512_mul_pd(a.hi, b.hi)}; }
  friend Lanes16 operator/(Lanes16 a, Lanes16 b) noexcept { return {_mm512_div_pd(a.lo, b.lo), _mm512_div_pd(a.hi, b.hi)}; }
  friend Lanes16 operator-(Lanes16 a) noexcept {
    const __m512i m = _mm512_set1_epi64(static_cast<long long>(0x8000000000000000ULL));
    return {_mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a.lo), m)), _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a.hi), m))};
  }
  template <int P>
  static M cmp(Lanes16 a, Lanes16 b) noexcept {
    return static_cast<M>(static_cast<unsigned>(_mm512_cmp_pd_mask(a.lo, b.lo, P)) | (static_cast<unsigned>(_mm512_cmp_pd_mask(a.hi, b.hi, P)) << 8));
  }
  friend M operator<(Lanes16 a, Lanes16 b) noexcept { return cmp<_CMP_LT_OQ>(a, b); }
  friend M operator<=(Lanes16 a, Lanes16 b) noexcept { return cmp<_CMP_LE_OQ>(a, b); }
  friend M operator>(Lanes16 a, Lanes16 b) noexcept { return cmp<_CMP_GT_OQ>(a, b); }
  friend M operator>=(Lanes16 a, Lanes16 b) noexcept { return cmp<_CMP_GE_OQ>(a, b); }
  friend M operator==(Lanes16 a, Lanes16 b) noexcept { return cmp<_CMP_EQ_OQ>(a, b); }
};
using L = Lanes16;
inline L select(L::M m, L a, L b) noexcept {
  return {_mm512_mask_blend_pd(static_cast<__mmask8>(m & 0xffu), b.lo, a.lo), _mm512_mask_blend_pd(static_cast<__mmask8>(m >> 8), b.hi, a.hi)};
}
inline L::M mask_and(L::M a, L::M b) noexcept { return static_cast<L::M>(a & b); }
inline L::M mask_or(L::M a, L::M b) noexcept { return static_cast<L::M>(a | b); }
inline L::M mask_not(L::M a) noexcept { return static_cast<L::M>(~a); }
inline bool mask_lane(L::M m, int i) noexcept { return ((m >> i) & 1u) != 0; }
inline L vabs(L a) noexcept { return {_mm512_abs_pd(a.lo), _mm512_abs_pd(a.hi)}; }
// GCC 12 false positive, GCC bug 105593: _mm512_sqrt_pd and _mm512_roundscale_pd pass
// _mm512_undefined_pd() (a self-initialised __m512d, the pass-through operand of an all-ones mask,
// never read) and GCC reports it as -W(maybe-)uninitialized where they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
inline L vsqrt(L a) noexcept { return {_mm512_sqrt_pd(a.lo), _mm512_sqrt_pd(a.hi)}; }
inline L vtrunc(L a) noexcept {
  return {_mm512_roundscale_pd(a.lo, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), _mm512_roundscale_pd(a.hi, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC)};
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
inline void vsincos(L a, L& s, L& c) noexcept {
  const Sleef___m512d_2 r0 = Sleef_finz_sincosd8_u10avx512f(a.lo), r1 = Sleef_finz_sincosd8_u10avx512f(a.hi);
  s.lo = r0.x; c.lo = r0.y; s.hi = r1.x; c.hi = r1.y;
}
inline L vexp(L a) noexcept { return {Sleef_finz_expd8_u10avx512f(a.lo), Sleef_finz_expd8_u10avx512f(a.hi)}; }
inline constexpr const char* isa_name = "avx512f+fma x2";

#elif SASMC_LANE_W == 8
struct Lanes8 {
  static constexpr int W = 8;
  using M = __mmask8;
  __m512d v;
  static Lanes8 set1(double x) noexcept { return {_mm512_set1_pd(x)}; }
  static Lanes8 load(const double* p) noexcept { return {_mm512_loadu_pd(p)}; }
  void store(double* p) const noexcept { _mm512_storeu_pd(p, v); }
  friend Lanes8 operator+(Lanes8 a, Lanes8 b) noexcept { return {_mm512_add_pd(a.v, b.v)}; }
  friend Lanes8 operator-(Lanes8 a, Lanes8 b) noexcept { return {_mm512_sub_pd(a.v, b.v)}; }
  friend Lanes8 operator*(Lanes8 a, Lanes8 b) noexcept { return {_mm512_mul_pd(a.v, b.v)}; }
  friend Lanes8 operator/(Lanes8 a, Lanes8 b) noexcept { return {_mm512_div_pd(a.v, b.v)}; }
  friend Lanes8 operator-(Lanes8 a) noexcept { return {_mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a.v), _mm512_set1_epi64(static_cast<long long>(0x8000000000000000ULL))))}; }
  friend M operator<(Lanes8 a, Lanes8 b) noexcept { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ); }
  friend M operator<=(Lanes8 a, Lanes8 b) noexcept { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ); }
  friend M operator>(Lanes8 a, Lanes8 b) noexcept { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ); }
  friend M operator>=(Lanes8 a, Lanes8 b) noexcept { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ); }
  friend M operator==(Lanes8 a, Lanes8 b) noexcept { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_EQ_OQ); }
};
using L = Lanes8;
inline L select(L::M m, L a, L b) noexcept { return {_mm512_mask_blend_pd(m, b.v, a.v)}; }
inline L::M mask_and(L::M a, L::M b) noexcept { return static_cast<L::M>(a & b); }
inline L::M mask_or(L::M a, L::M b) noexcept { return static_cast<L::M>(a | b); }
inline L::M mask_not(L::M a) noexcept { return static_cast<L::M>(~a); }
inline bool mask_lane(L::M m, int i) noexcept { return ((m >> i) & 1u) != 0; }
inline L vabs(L a) noexcept { return {_mm512_abs_pd(a.v)}; }
// GCC 12 false positive, GCC bug 105593 (see Lanes16).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
inline L vsqrt(L a) noexcept { return {_mm512_sqrt_pd(a.v)}; }
inline L vtrunc(L a) noexcept { return {_mm512_roundscale_pd(a.v, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC)}; }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
inline void vsincos(L a, L& s, L& c) noexcept {
  const Sleef___m512d_2 r = Sleef_finz_sincosd8_u10avx512f(a.v);
  s.v = r.x;
  c.v = r.y;
}
inline L vexp(L a) noexcept { return {Sleef_finz_expd8_u10avx512f(a.v)}; }
inline constexpr const char* isa_name = "avx512f+fma";

#elif SASMC_LANE_W == 4
struct Lanes4 {
  static constexpr int W = 4;
  using M = __m256d;
  __m256d v;
  static Lanes4 set1(double x) noexcept { return {_mm256_set1_pd(x)}; }
  static Lanes4 load(const double* p) noexcept { return {_mm256_loadu_pd(p)}; }
  void store(double* p) const noexcept { _mm256_storeu_pd(p, v); }
  friend Lanes4 operator+(Lanes4 a, Lanes4 b) noexcept { return {_mm256_add_pd(a.v, b.v)}; }
  friend Lanes4 operator-(Lanes4 a, Lanes4 b) noexcept { return {_mm256_sub_pd(a.v, b.v)}; }
  friend Lanes4 operator*(Lanes4 a, Lanes4 b) noexcept { return {_mm256_mul_pd(a.v, b.v)}; }
  friend Lanes4 operator/(Lanes4 a, Lanes4 b) noexcept { return {_mm256_div_pd(a.v, b.v)}; }
  friend Lanes4 operator-(Lanes4 a) noexcept { return {_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))}; }
  friend M operator<(Lanes4 a, Lanes4 b) noexcept { return _mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ); }
  friend M operator<=(Lanes4 a, Lanes4 b) noexcept { return _mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ); }
  friend M operator>(Lanes4 a, Lanes4 b) noexcept { return _mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ); }
  friend M operator>=(Lanes4 a, Lanes4 b) noexcept { return _mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ); }
  friend M operator==(Lanes4 a, Lanes4 b) noexcept { return _mm256_cmp_pd(a.v, b.v, _CMP_EQ_OQ); }
};
using L = Lanes4;
inline L select(L::M m, L a, L b) noexcept { return {_mm256_blendv_pd(b.v, a.v, m)}; }
inline L::M mask_and(L::M a, L::M b) noexcept { return _mm256_and_pd(a, b); }
inline L::M mask_or(L::M a, L::M b) noexcept { return _mm256_or_pd(a, b); }
inline L::M mask_not(L::M a) noexcept { return _mm256_xor_pd(a, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))); }
inline bool mask_lane(L::M m, int i) noexcept { return ((_mm256_movemask_pd(m) >> i) & 1) != 0; }
inline L vsqrt(L a) noexcept { return {_mm256_sqrt_pd(a.v)}; }
inline L vabs(L a) noexcept { return {_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v)}; }
inline L vtrunc(L a) noexcept { return {_mm256_round_pd(a.v, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC)}; }
inline void vsincos(L a, L& s, L& c) noexcept {
  const Sleef___m256d_2 r = Sleef_finz_sincosd4_u10avx2(a.v);
  s.v = r.x;
  c.v = r.y;
}
inline L vexp(L a) noexcept { return {Sleef_finz_expd4_u10avx2(a.v)}; }
inline constexpr const char* isa_name = "avx2+fma";

#elif SASMC_LANE_W == 1
struct Lanes1 {
  static constexpr int W = 1;
  using M = bool;
  double v;
  static Lanes1 set1(double x) noexcept { return {x}; }
  static Lanes1 load(const double* p) noexcept { return {*p}; }
  void store(double* p) const noexcept { *p = v; }
  friend Lanes1 operator+(Lanes1 a, Lanes1 b) noexcept { return {a.v + b.v}; }
  friend Lanes1 operator-(Lanes1 a, Lanes1 b) noexcept { return {a.v - b.v}; }
  friend Lanes1 operator*(Lanes1 a, Lanes1 b) noexcept { return {a.v * b.v}; }
  friend Lanes1 operator/(Lanes1 a, Lanes1 b) noexcept { return {a.v / b.v}; }
  friend Lanes1 operator-(Lanes1 a) noexcept { return {-a.v}; }
  friend M operator<(Lanes1 a, Lanes1 b) noexcept { return a.v < b.v; }
  friend M operator<=(Lanes1 a, Lanes1 b) noexcept { return a.v <= b.v; }
  friend M operator>(Lanes1 a, Lanes1 b) noexcept { return a.v > b.v; }
  friend M operator>=(Lanes1 a, Lanes1 b) noexcept { return a.v >= b.v; }
  friend M operator==(Lanes1 a, Lanes1 b) noexcept { return a.v == b.v; }
};
using L = Lanes1;
inline L select(bool m, L a, L b) noexcept { return m ? a : b; }
inline bool mask_and(bool a, bool b) noexcept { return a && b; }
inline bool mask_or(bool a, bool b) noexcept { return a || b; }
inline bool mask_not(bool a) noexcept { return !a; }
inline bool mask_lane(bool m, int) noexcept { return m; }
inline L vabs(L a) noexcept { return {__builtin_fabs(a.v)}; }
inline L vtrunc(L a) noexcept { return {__builtin_trunc(a.v)}; }
#if SASMC_LANE_FMA
inline L vsqrt(L a) noexcept { return {__builtin_sqrt(a.v)}; }
inline void vsincos(L a, L& s, L& c) noexcept {
  const Sleef_double_2 r = Sleef_finz_sincosd1_u10purecfma(a.v);
  s.v = r.x;
  c.v = r.y;
}
inline L vexp(L a) noexcept { return {Sleef_finz_expd1_u10purecfma(a.v)}; }
inline constexpr const char* isa_name = "scalar+fma";
#else
// No FMA on this CPU: SLEEF's portable C functions, whose last bits differ from the FMA family
// (the store records the math path, so `merge` and `compare` can say so).
inline L vsqrt(L a) noexcept { return {__builtin_sqrt(a.v)}; }
inline void vsincos(L a, L& s, L& c) noexcept {
  const Sleef_double_2 r = Sleef_sincosd1_u10purec(a.v);
  s.v = r.x;
  c.v = r.y;
}
inline L vexp(L a) noexcept { return {Sleef_expd1_u10purec(a.v)}; }
inline constexpr const char* isa_name = "scalar (no fma)";
#endif
#else
#error "SASMC_LANE_W must be 1, 4 or 8"
#endif

// Operations written once over the lane type.
inline L operator+(L a, double b) noexcept { return a + L::set1(b); }
inline L operator-(L a, double b) noexcept { return a - L::set1(b); }
inline L operator+(double a, L b) noexcept { return L::set1(a) + b; }
inline L operator-(double a, L b) noexcept { return L::set1(a) - b; }
inline L operator*(double a, L b) noexcept { return L::set1(a) * b; }
inline L operator*(L a, double b) noexcept { return a * L::set1(b); }
inline L vmax(L a, L b) noexcept { return select(a < b, b, a); }  // std::max(a, b)
inline L vmin(L a, L b) noexcept { return select(b < a, b, a); }  // std::min(a, b)
inline L zero() noexcept { return L::set1(0.0); }
// std::round: half away from zero. x − trunc(x) is exact, so the test |x − trunc(x)| >= 1/2 is too.
inline L vround(L x) noexcept {
  const L t = vtrunc(x);
  return select(vabs(x - t) >= L::set1(0.5), t + select(x < zero(), L::set1(-1.0), L::set1(1.0)), t);
}
// std::clamp(v, lo, hi)
inline L vclamp(L v, L lo, L hi) noexcept { return select(v < lo, lo, select(hi < v, hi, v)); }
// Finite lanes: |x| < inf is false for ±inf and NaN.
inline L::M finite(L a) noexcept { return vabs(a) < L::set1(__builtin_inf()); }
inline double lane(L a, int i) noexcept {
  double b[L::W];
  a.store(b);
  return b[i];
}

}  // namespace
}  // namespace sasmc::lanes
