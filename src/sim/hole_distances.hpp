#pragma once
// Internal: the exact distances behind the analytic hole contact (hole_contact.cpp), one
// sample at a time and a whole circle of samples at a time.
//
// The scans of hole_contact.cpp compare the distance of every sample of a circle (32 on a
// rim, 64 on an edge circle) and build a contact for the few they keep. The batch
// functions here compute a circle's distances several samples at a time with no branch:
// both sides of each branch are computed and the one the scalar function takes is
// selected. Two at a time by SSE2 (part of every x86-64), four at a time by AVX where the
// processor has it (hole_distances_avx.hpp, chosen at run time). The operations and their
// order are those of the scalar functions (IEEE add, multiply, square root and compare
// give the same bits in a vector register; no fused multiply-add), so each batch distance
// equals the scalar one to the last bit whichever way it was computed
// (tests/sim/hole_contact_test.cpp checks every way on drawn cylinders). The vector max
// takes its operands in the order that makes it std::max's (a < b ? b : a is max_pd(b, a)),
// so a NaN or a signed zero comes out as the scalar code's does. Without SSE2 the batch
// functions call the scalar ones.

#include "hole_contact.hpp"

#include <LinearMath/btVector3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__) && !defined(QUATASC_HOLE_SCALAR)
#include <emmintrin.h>
#define QUATASC_HOLE_SSE2 1
#endif

namespace quatasc::sim::detail {

// Signed distance of point q (plate frame) to the plate's core (shrunk by m), its outward
// normal n and whether q lies over the plate's square. Exact for the core: a rectangle
// ρ >= Rc, z_bot <= z <= z_top in the (ρ, z) half-plane, rotated about z. With kNormal
// false only d is computed (the sample scans need no more), by the same arithmetic, so it
// is the same number to the last bit.
template <bool kNormal>
inline bool plate_core_distance(const HolePlateShape& p, const btVector3& q, double& d, btVector3& n) {
  const double a = p.half_size();
  if (std::abs(q.x()) > a || std::abs(q.y()) > a) return false;  // the plate boxes beyond carry it
  const double m = p.margin(), Rc = p.bore_radius() + m, z_top = -m, z_bot = -p.thickness() + m;
  const double rho = std::sqrt(q.x() * q.x() + q.y() * q.y());
  const double d_bore = Rc - rho, d_top = q.z() - z_top, d_bot = z_bot - q.z();
  if (d_bore <= 0 && d_top <= 0 && d_bot <= 0) {  // inside: leave by the nearest face
    d = std::max({d_bore, d_top, d_bot});
    if constexpr (kNormal) {
      const btVector3 radial = rho > 1e-12 ? btVector3(q.x() / rho, q.y() / rho, 0) : btVector3(1, 0, 0);
      n = d == d_bore ? -radial : (d == d_top ? btVector3(0, 0, 1) : btVector3(0, 0, -1));
    }
    return true;
  }
  const double ex = std::max(d_bore, 0.0);
  const double ez = d_top > 0 ? d_top : std::max(d_bot, 0.0), sz = d_top > 0 ? 1.0 : -1.0;
  d = std::sqrt(ex * ex + ez * ez);
  if constexpr (kNormal) {
    const btVector3 radial = rho > 1e-12 ? btVector3(q.x() / rho, q.y() / rho, 0) : btVector3(1, 0, 0);
    n = (-ex * radial + btVector3(0, 0, sz * ez)) / d;
  }
  return true;
}

// The cylinder in the plate frame: centre c, unit axis u, radial axes e1, e2; core radius
// rc and half-length hc; margin m.
struct Cylinder {
  btVector3 c, u, e1, e2;
  double rc, hc, m;
};

// Signed distance of point P to the cylinder's core and its outward normal there (kNormal
// false: d, via_face and side only, by the same arithmetic).
template <bool kNormal>
inline void cylinder_core_distance(const Cylinder& cy, const btVector3& P, double& d, btVector3& n, bool& via_face,
                                   double& side) {
  const btVector3 w = P - cy.c;
  const double s = w.dot(cy.u);
  const btVector3 v = w - s * cy.u;
  const double rho = v.length();
  side = s >= 0 ? 1.0 : -1.0;
  const double dx = rho - cy.rc, dz = std::abs(s) - cy.hc;
  if (dx <= 0 && dz <= 0) {
    via_face = dz > dx;
    d = std::max(dx, dz);
    if constexpr (kNormal) n = via_face ? side * cy.u : (rho > 1e-12 ? v / rho : cy.e1);
    return;
  }
  const double ex = std::max(dx, 0.0), ez = std::max(dz, 0.0);
  via_face = ex == 0.0;
  d = std::sqrt(ex * ex + ez * ez);
  if constexpr (kNormal) n = (ex * (rho > 1e-12 ? v / rho : cy.e1) + (side * ez) * cy.u) / d;
}

// rim_contact's distance alone (+inf where it finds no contact).
inline double rim_distance(const HolePlateShape& p, const Cylinder& cy, double k, double cs, double sn) {
  const btVector3 q = cy.c + (k * cy.hc) * cy.u + cy.rc * (cs * cy.e1 + sn * cy.e2);
  double d;
  btVector3 unused;
  if (!plate_core_distance<false>(p, q, d, unused)) return std::numeric_limits<double>::infinity();
  return d - p.margin() - cy.m;
}

// edge_contact's distance alone (+inf where it finds no contact).
inline double edge_distance(const HolePlateShape& p, const Cylinder& cy, double z_e, const bool (&covers)[2], double cs,
                            double sn) {
  const double Rc = p.bore_radius() + p.margin();
  const btVector3 P(Rc * cs, Rc * sn, z_e);
  double d, side;
  btVector3 unused;
  bool via_face;
  cylinder_core_distance<false>(cy, P, d, unused, via_face, side);
  if (via_face && covers[side > 0 ? 1 : 0]) return std::numeric_limits<double>::infinity();
  return d - p.margin() - cy.m;
}

#ifdef QUATASC_HOLE_SSE2
namespace simd {
inline __m128d select(__m128d mask, __m128d if_true, __m128d if_false) {
  return _mm_or_pd(_mm_and_pd(mask, if_true), _mm_andnot_pd(mask, if_false));
}
inline __m128d abs(__m128d x) { return _mm_andnot_pd(_mm_set1_pd(-0.0), x); }
}  // namespace simd
#endif

/// rim_distance of every sample i of rim k: D[i] for (cs[i], sn[i]), two at a time.
template <int N>
void rim_distances_sse2(const HolePlateShape& p, const Cylinder& cy, double k, const std::array<double, N>& cs,
                        const std::array<double, N>& sn, double (&D)[N]) {
#ifdef QUATASC_HOLE_SSE2
  static_assert(N % 2 == 0, "two samples at a time");
  using namespace simd;
  // q = (c + (k hc) u) + rc (cs e1 + sn e2), per component, as btVector3 evaluates it.
  const btVector3 base = cy.c + (k * cy.hc) * cy.u;
  const double m = p.margin();
  const __m128d bx = _mm_set1_pd(base.x()), by = _mm_set1_pd(base.y()), bz = _mm_set1_pd(base.z());
  const __m128d e1x = _mm_set1_pd(cy.e1.x()), e1y = _mm_set1_pd(cy.e1.y()), e1z = _mm_set1_pd(cy.e1.z());
  const __m128d e2x = _mm_set1_pd(cy.e2.x()), e2y = _mm_set1_pd(cy.e2.y()), e2z = _mm_set1_pd(cy.e2.z());
  const __m128d rc = _mm_set1_pd(cy.rc), a = _mm_set1_pd(p.half_size()), Rc = _mm_set1_pd(p.bore_radius() + m);
  const __m128d z_top = _mm_set1_pd(-m), z_bot = _mm_set1_pd(-p.thickness() + m);
  const __m128d margin = _mm_set1_pd(m), m_cyl = _mm_set1_pd(cy.m), zero = _mm_setzero_pd();
  const __m128d inf = _mm_set1_pd(std::numeric_limits<double>::infinity());
  for (int i = 0; i < N; i += 2) {
    const __m128d c = _mm_loadu_pd(&cs[static_cast<std::size_t>(i)]),
                  s = _mm_loadu_pd(&sn[static_cast<std::size_t>(i)]);
    const __m128d qx = _mm_add_pd(bx, _mm_mul_pd(_mm_add_pd(_mm_mul_pd(e1x, c), _mm_mul_pd(e2x, s)), rc));
    const __m128d qy = _mm_add_pd(by, _mm_mul_pd(_mm_add_pd(_mm_mul_pd(e1y, c), _mm_mul_pd(e2y, s)), rc));
    const __m128d qz = _mm_add_pd(bz, _mm_mul_pd(_mm_add_pd(_mm_mul_pd(e1z, c), _mm_mul_pd(e2z, s)), rc));
    const __m128d beyond = _mm_or_pd(_mm_cmpgt_pd(abs(qx), a), _mm_cmpgt_pd(abs(qy), a));
    const __m128d rho = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(qx, qx), _mm_mul_pd(qy, qy)));
    const __m128d d_bore = _mm_sub_pd(Rc, rho), d_top = _mm_sub_pd(qz, z_top), d_bot = _mm_sub_pd(z_bot, qz);
    const __m128d inside =
        _mm_and_pd(_mm_and_pd(_mm_cmple_pd(d_bore, zero), _mm_cmple_pd(d_top, zero)), _mm_cmple_pd(d_bot, zero));
    const __m128d d_in = _mm_max_pd(d_bot, _mm_max_pd(d_top, d_bore));
    const __m128d ex = _mm_max_pd(zero, d_bore);
    const __m128d ez = select(_mm_cmpgt_pd(d_top, zero), d_top, _mm_max_pd(zero, d_bot));
    const __m128d d_out = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ez, ez)));
    const __m128d d = _mm_sub_pd(_mm_sub_pd(select(inside, d_in, d_out), margin), m_cyl);
    _mm_storeu_pd(&D[i], select(beyond, inf, d));
  }
#else
  for (int i = 0; i < N; ++i)
    D[i] = rim_distance(p, cy, k, cs[static_cast<std::size_t>(i)], sn[static_cast<std::size_t>(i)]);
#endif
}

/// edge_distance of every sample i of the edge circle at height z_e: D[i] for (cs[i], sn[i]),
/// two at a time.
template <int N>
void edge_distances_sse2(const HolePlateShape& p, const Cylinder& cy, double z_e, const bool (&covers)[2],
                         const std::array<double, N>& cs, const std::array<double, N>& sn, double (&D)[N]) {
#ifdef QUATASC_HOLE_SSE2
  static_assert(N % 2 == 0, "two samples at a time");
  using namespace simd;
  const double m = p.margin();
  const __m128d Rc = _mm_set1_pd(p.bore_radius() + m);
  const __m128d cx = _mm_set1_pd(cy.c.x()), cyy = _mm_set1_pd(cy.c.y());
  const __m128d wz = _mm_set1_pd(z_e - cy.c.z());
  const __m128d ux = _mm_set1_pd(cy.u.x()), uy = _mm_set1_pd(cy.u.y()), uz = _mm_set1_pd(cy.u.z());
  const __m128d rc = _mm_set1_pd(cy.rc), hc = _mm_set1_pd(cy.hc);
  const __m128d margin = _mm_set1_pd(m), m_cyl = _mm_set1_pd(cy.m), zero = _mm_setzero_pd();
  const __m128d inf = _mm_set1_pd(std::numeric_limits<double>::infinity());
  const __m128d all = _mm_castsi128_pd(_mm_set1_epi32(-1)), none = zero;
  const __m128d covers_neg = covers[0] ? all : none, covers_pos = covers[1] ? all : none;
  for (int i = 0; i < N; i += 2) {
    const __m128d c = _mm_loadu_pd(&cs[static_cast<std::size_t>(i)]),
                  s = _mm_loadu_pd(&sn[static_cast<std::size_t>(i)]);
    // w = P - c with P = (Rc cs, Rc sn, z_e); s_u = w . u; v = w - s_u u; rho = |v|.
    const __m128d wx = _mm_sub_pd(_mm_mul_pd(Rc, c), cx), wy = _mm_sub_pd(_mm_mul_pd(Rc, s), cyy);
    const __m128d su = _mm_add_pd(_mm_add_pd(_mm_mul_pd(wx, ux), _mm_mul_pd(wy, uy)), _mm_mul_pd(wz, uz));
    const __m128d vx = _mm_sub_pd(wx, _mm_mul_pd(ux, su)), vy = _mm_sub_pd(wy, _mm_mul_pd(uy, su)),
                  vz = _mm_sub_pd(wz, _mm_mul_pd(uz, su));
    const __m128d rho = _mm_sqrt_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(vx, vx), _mm_mul_pd(vy, vy)), _mm_mul_pd(vz, vz)));
    const __m128d dx = _mm_sub_pd(rho, rc), dz = _mm_sub_pd(abs(su), hc);
    const __m128d inside = _mm_and_pd(_mm_cmple_pd(dx, zero), _mm_cmple_pd(dz, zero));
    const __m128d ex = _mm_max_pd(zero, dx), ez = _mm_max_pd(zero, dz);
    const __m128d via_face = select(inside, _mm_cmpgt_pd(dz, dx), _mm_cmpeq_pd(ex, zero));
    const __m128d d_in = _mm_max_pd(dz, dx);
    const __m128d d_out = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ez, ez)));
    const __m128d covered = select(_mm_cmpge_pd(su, zero), covers_pos, covers_neg);
    const __m128d d = _mm_sub_pd(_mm_sub_pd(select(inside, d_in, d_out), margin), m_cyl);
    _mm_storeu_pd(&D[i], select(_mm_and_pd(via_face, covered), inf, d));
  }
#else
  for (int i = 0; i < N; ++i)
    D[i] = edge_distance(p, cy, z_e, covers, cs[static_cast<std::size_t>(i)], sn[static_cast<std::size_t>(i)]);
#endif
}

/// The samples i of a circle of N (<= 64) distances that are below threshold and a local
/// minimum, D[i] < D[i-1] and D[i] <= D[i+1] (around the circle): bit i of the result.
/// The scans' test, two samples at a time; +inf (no contact) is never below threshold.
template <int N>
std::uint64_t local_minima(const double (&D)[N], double threshold) {
  static_assert(N >= 2 && N <= 64, "a bit per sample");
  double around[N + 2];  // D with its last sample before it and its first after it
  around[0] = D[N - 1];
  std::copy(D, D + N, around + 1);
  around[N + 1] = D[0];
  std::uint64_t mask = 0;
#ifdef QUATASC_HOLE_SSE2
  static_assert(N % 2 == 0, "two samples at a time");
  const __m128d limit = _mm_set1_pd(threshold);
  for (int i = 0; i < N; i += 2) {
    const __m128d d = _mm_loadu_pd(around + i + 1), prev = _mm_loadu_pd(around + i),
                  next = _mm_loadu_pd(around + i + 2);
    const __m128d kept = _mm_and_pd(_mm_and_pd(_mm_cmplt_pd(d, limit), _mm_cmplt_pd(d, prev)), _mm_cmple_pd(d, next));
    mask |= static_cast<std::uint64_t>(_mm_movemask_pd(kept)) << i;
  }
#else
  for (int i = 0; i < N; ++i) {
    const double d = around[i + 1];
    if (d < threshold && d < around[i] && d <= around[i + 2]) mask |= std::uint64_t{1} << i;
  }
#endif
  return mask;
}

}  // namespace quatasc::sim::detail

#include "hole_distances_avx.hpp"

namespace quatasc::sim::detail {

/// rim_distance of every sample of rim k, by the widest way the processor has.
template <int N>
void rim_distances(const HolePlateShape& p, const Cylinder& cy, double k, const std::array<double, N>& cs,
                   const std::array<double, N>& sn, double (&D)[N]) {
#ifdef QUATASC_HOLE_AVX
  if (cpu_has_avx()) return rim_distances_avx<N>(p, cy, k, cs, sn, D);
#endif
  rim_distances_sse2<N>(p, cy, k, cs, sn, D);
}

/// edge_distance of every sample of the edge circle at z_e, by the widest way the processor has.
template <int N>
void edge_distances(const HolePlateShape& p, const Cylinder& cy, double z_e, const bool (&covers)[2],
                    const std::array<double, N>& cs, const std::array<double, N>& sn, double (&D)[N]) {
#ifdef QUATASC_HOLE_AVX
  if (cpu_has_avx()) return edge_distances_avx<N>(p, cy, z_e, covers, cs, sn, D);
#endif
  edge_distances_sse2<N>(p, cy, z_e, covers, cs, sn, D);
}

}  // namespace quatasc::sim::detail
