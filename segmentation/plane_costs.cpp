#include "segmentation/plane_costs.h"

#include <algorithm>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define CADINSPECT_PLANE_COSTS_X86 1
#endif

namespace cadinspect::local_fit {
namespace {

size_t Padded(size_t hypotheses) {
  return (hypotheses + kPlaneCostBlock - 1) / kPlaneCostBlock * kPlaneCostBlock;
}

#ifdef CADINSPECT_PLANE_COSTS_X86
// Four hypotheses per instruction; each cost stays in a register over the neighbours.
__attribute__((target("avx"))) void CostsAvx(const double* nx, const double* ny, const double* nz,
                                             size_t padded, const double* x, const double* y,
                                             const double* z, const double* inv_limit, size_t m,
                                             double* cost) {
  const __m256d one = _mm256_set1_pd(1.0);
  for (size_t h = 0; h < padded; h += 4) {
    const __m256d hx = _mm256_loadu_pd(nx + h), hy = _mm256_loadu_pd(ny + h), hz = _mm256_loadu_pd(nz + h);
    __m256d acc = _mm256_setzero_pd();
    for (size_t i = 0; i < m; ++i) {
      const __m256d dot = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_broadcast_sd(x + i), hx),
                                                      _mm256_mul_pd(_mm256_broadcast_sd(y + i), hy)),
                                        _mm256_mul_pd(_mm256_broadcast_sd(z + i), hz));
      const __m256d t = _mm256_mul_pd(dot, _mm256_broadcast_sd(inv_limit + i));
      acc = _mm256_add_pd(acc, _mm256_min_pd(_mm256_mul_pd(t, t), one));
    }
    _mm256_storeu_pd(cost + h, acc);
  }
}

// Two hypotheses per instruction (SSE2 is part of x86-64).
void CostsSse2(const double* nx, const double* ny, const double* nz, size_t padded, const double* x,
               const double* y, const double* z, const double* inv_limit, size_t m, double* cost) {
  const __m128d one = _mm_set1_pd(1.0);
  for (size_t h = 0; h < padded; h += 2) {
    const __m128d hx = _mm_loadu_pd(nx + h), hy = _mm_loadu_pd(ny + h), hz = _mm_loadu_pd(nz + h);
    __m128d acc = _mm_setzero_pd();
    for (size_t i = 0; i < m; ++i) {
      const __m128d dot = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_set1_pd(x[i]), hx), _mm_mul_pd(_mm_set1_pd(y[i]), hy)),
                                     _mm_mul_pd(_mm_set1_pd(z[i]), hz));
      const __m128d t = _mm_mul_pd(dot, _mm_set1_pd(inv_limit[i]));
      acc = _mm_add_pd(acc, _mm_min_pd(_mm_mul_pd(t, t), one));
    }
    _mm_storeu_pd(cost + h, acc);
  }
}

bool HasAvx() {
  static const bool has = __builtin_cpu_supports("avx");
  return has;
}
#endif

}  // namespace

void PlaneHypothesisCosts(const double* nx, const double* ny, const double* nz, size_t hypotheses,
                          const double* x, const double* y, const double* z, const double* inv_limit,
                          size_t neighbours, double* cost) {
  const size_t padded = Padded(hypotheses);
#ifdef CADINSPECT_PLANE_COSTS_X86
  if (HasAvx()) return CostsAvx(nx, ny, nz, padded, x, y, z, inv_limit, neighbours, cost);
  return CostsSse2(nx, ny, nz, padded, x, y, z, inv_limit, neighbours, cost);
#else
  for (size_t h = 0; h < padded; ++h) {
    double acc = 0.0;
    for (size_t i = 0; i < neighbours; ++i) {
      // _mm_min_pd(a, 1) returns 1 unless a < 1 (also for NaN): written so.
      const double t = ((x[i] * nx[h] + y[i] * ny[h]) + z[i] * nz[h]) * inv_limit[i];
      const double t2 = t * t;
      acc += t2 < 1.0 ? t2 : 1.0;
    }
    cost[h] = acc;
  }
#endif
}

}  // namespace cadinspect::local_fit
