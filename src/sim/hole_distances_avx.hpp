#pragma once
// Internal: the hole contact's batch distances four samples at a time, by AVX (included by
// hole_distances.hpp, which chooses them at run time where the processor has AVX).
//
// These are the SSE2 functions of hole_distances.hpp in 256-bit registers: the same
// operations in the same order, the same selects (and, and-not, or on masks of all ones or
// all zeros), the compares by their ordered quiet predicates (false on NaN, as SSE2's are). Only
// "avx" is enabled for them, never "fma", so the compiler cannot fuse a multiply and an add:
// every distance is the scalar one to the last bit (tests/sim/hole_contact_test.cpp). Built
// by GCC and Clang on x86-64 only; elsewhere QUATASC_HOLE_AVX is not defined.

#include <array>
#include <limits>

#if defined(QUATASC_HOLE_SSE2) && (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#include <immintrin.h>
#define QUATASC_HOLE_AVX 1
#endif

#ifdef QUATASC_HOLE_AVX
namespace quatasc::sim::detail {

/// Whether this processor (and its operating system) runs AVX: asked once.
inline bool cpu_has_avx() {
  static const bool has = __builtin_cpu_supports("avx");
  return has;
}

namespace avx {
__attribute__((target("avx"))) inline __m256d select(__m256d mask, __m256d if_true, __m256d if_false) {
  // Not _mm256_blendv_pd: GCC 12 turns that one into a branch per lane here.
  return _mm256_or_pd(_mm256_and_pd(mask, if_true), _mm256_andnot_pd(mask, if_false));
}
__attribute__((target("avx"))) inline __m256d abs(__m256d x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
__attribute__((target("avx"))) inline __m256d gt(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
__attribute__((target("avx"))) inline __m256d ge(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
__attribute__((target("avx"))) inline __m256d le(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
__attribute__((target("avx"))) inline __m256d eq(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
}  // namespace avx

/// rim_distances_sse2, four samples at a time. Call only where cpu_has_avx().
template <int N>
__attribute__((target("avx"))) void rim_distances_avx(const HolePlateShape& p, const Cylinder& cy, double k,
                                                      const std::array<double, N>& cs, const std::array<double, N>& sn,
                                                      double (&D)[N]) {
  static_assert(N % 4 == 0, "four samples at a time");
  using namespace avx;
  const btVector3 base = cy.c + (k * cy.hc) * cy.u;
  const double m = p.margin();
  const __m256d bx = _mm256_set1_pd(base.x()), by = _mm256_set1_pd(base.y()), bz = _mm256_set1_pd(base.z());
  const __m256d e1x = _mm256_set1_pd(cy.e1.x()), e1y = _mm256_set1_pd(cy.e1.y()), e1z = _mm256_set1_pd(cy.e1.z());
  const __m256d e2x = _mm256_set1_pd(cy.e2.x()), e2y = _mm256_set1_pd(cy.e2.y()), e2z = _mm256_set1_pd(cy.e2.z());
  const __m256d rc = _mm256_set1_pd(cy.rc), a = _mm256_set1_pd(p.half_size()), Rc = _mm256_set1_pd(p.bore_radius() + m);
  const __m256d z_top = _mm256_set1_pd(-m), z_bot = _mm256_set1_pd(-p.thickness() + m);
  const __m256d margin = _mm256_set1_pd(m), m_cyl = _mm256_set1_pd(cy.m), zero = _mm256_setzero_pd();
  const __m256d inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  for (int i = 0; i < N; i += 4) {
    const __m256d c = _mm256_loadu_pd(&cs[static_cast<std::size_t>(i)]),
                  s = _mm256_loadu_pd(&sn[static_cast<std::size_t>(i)]);
    const __m256d qx =
        _mm256_add_pd(bx, _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(e1x, c), _mm256_mul_pd(e2x, s)), rc));
    const __m256d qy =
        _mm256_add_pd(by, _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(e1y, c), _mm256_mul_pd(e2y, s)), rc));
    const __m256d qz =
        _mm256_add_pd(bz, _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(e1z, c), _mm256_mul_pd(e2z, s)), rc));
    const __m256d beyond = _mm256_or_pd(gt(abs(qx), a), gt(abs(qy), a));
    const __m256d rho = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(qx, qx), _mm256_mul_pd(qy, qy)));
    const __m256d d_bore = _mm256_sub_pd(Rc, rho), d_top = _mm256_sub_pd(qz, z_top), d_bot = _mm256_sub_pd(z_bot, qz);
    const __m256d inside = _mm256_and_pd(_mm256_and_pd(le(d_bore, zero), le(d_top, zero)), le(d_bot, zero));
    const __m256d d_in = _mm256_max_pd(d_bot, _mm256_max_pd(d_top, d_bore));
    const __m256d ex = _mm256_max_pd(zero, d_bore);
    const __m256d ez = select(gt(d_top, zero), d_top, _mm256_max_pd(zero, d_bot));
    const __m256d d_out = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ez, ez)));
    const __m256d d = _mm256_sub_pd(_mm256_sub_pd(select(inside, d_in, d_out), margin), m_cyl);
    _mm256_storeu_pd(&D[i], select(beyond, inf, d));
  }
}

/// edge_distances_sse2, four samples at a time. Call only where cpu_has_avx().
template <int N>
__attribute__((target("avx"))) void edge_distances_avx(const HolePlateShape& p, const Cylinder& cy, double z_e,
                                                       const bool (&covers)[2], const std::array<double, N>& cs,
                                                       const std::array<double, N>& sn, double (&D)[N]) {
  static_assert(N % 4 == 0, "four samples at a time");
  using namespace avx;
  const double m = p.margin();
  const __m256d Rc = _mm256_set1_pd(p.bore_radius() + m);
  const __m256d cx = _mm256_set1_pd(cy.c.x()), cyy = _mm256_set1_pd(cy.c.y());
  const __m256d wz = _mm256_set1_pd(z_e - cy.c.z());
  const __m256d ux = _mm256_set1_pd(cy.u.x()), uy = _mm256_set1_pd(cy.u.y()), uz = _mm256_set1_pd(cy.u.z());
  const __m256d rc = _mm256_set1_pd(cy.rc), hc = _mm256_set1_pd(cy.hc);
  const __m256d margin = _mm256_set1_pd(m), m_cyl = _mm256_set1_pd(cy.m), zero = _mm256_setzero_pd();
  const __m256d inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi32(-1)), none = zero;
  const __m256d covers_neg = covers[0] ? all : none, covers_pos = covers[1] ? all : none;
  for (int i = 0; i < N; i += 4) {
    const __m256d c = _mm256_loadu_pd(&cs[static_cast<std::size_t>(i)]),
                  s = _mm256_loadu_pd(&sn[static_cast<std::size_t>(i)]);
    const __m256d wx = _mm256_sub_pd(_mm256_mul_pd(Rc, c), cx), wy = _mm256_sub_pd(_mm256_mul_pd(Rc, s), cyy);
    const __m256d su =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(wx, ux), _mm256_mul_pd(wy, uy)), _mm256_mul_pd(wz, uz));
    const __m256d vx = _mm256_sub_pd(wx, _mm256_mul_pd(ux, su)), vy = _mm256_sub_pd(wy, _mm256_mul_pd(uy, su)),
                  vz = _mm256_sub_pd(wz, _mm256_mul_pd(uz, su));
    const __m256d rho = _mm256_sqrt_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(vx, vx), _mm256_mul_pd(vy, vy)), _mm256_mul_pd(vz, vz)));
    const __m256d dx = _mm256_sub_pd(rho, rc), dz = _mm256_sub_pd(abs(su), hc);
    const __m256d inside = _mm256_and_pd(le(dx, zero), le(dz, zero));
    const __m256d ex = _mm256_max_pd(zero, dx), ez = _mm256_max_pd(zero, dz);
    const __m256d via_face = select(inside, gt(dz, dx), eq(ex, zero));
    const __m256d d_in = _mm256_max_pd(dz, dx);
    const __m256d d_out = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ez, ez)));
    const __m256d covered = select(ge(su, zero), covers_pos, covers_neg);
    const __m256d d = _mm256_sub_pd(_mm256_sub_pd(select(inside, d_in, d_out), margin), m_cyl);
    _mm256_storeu_pd(&D[i], select(_mm256_and_pd(via_face, covered), inf, d));
  }
}

}  // namespace quatasc::sim::detail
#endif
