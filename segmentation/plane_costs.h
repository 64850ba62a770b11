#pragma once
// MSAC costs of many plane hypotheses through one point at once, for the edge path of
// FitLocalSurface (segmentation/local_surface.cpp): vectorised across hypotheses, four at a
// time with AVX when the CPU has it, else two with SSE2, else one. Internal to segmentation/.

#include <cstddef>

namespace cadinspect::local_fit {

// Hypotheses are padded to whole blocks of this many (callers size their arrays so).
constexpr size_t kPlaneCostBlock = 4;

// cost[h] = sum over neighbours i (in index order) of min(t^2, 1), t = (x[i] nx[h] +
// y[i] ny[h] + z[i] nz[h]) * inv_limit[i], for h < hypotheses rounded up to kPlaneCostBlock
// (nx, ny, nz, cost hold that many; the padding's costs are garbage). Every path computes
// each term with the same operations in the same order (no FMA), so the costs are the same
// to the bit whichever instruction set runs.
void PlaneHypothesisCosts(const double* nx, const double* ny, const double* nz, size_t hypotheses,
                          const double* x, const double* y, const double* z, const double* inv_limit,
                          size_t neighbours, double* cost);

}  // namespace cadinspect::local_fit
