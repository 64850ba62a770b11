#include "registration/robust_scale.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cadinspect {
namespace {

// Residuals a rigid fit has absorbed: its 6 degrees of freedom.
constexpr double kPoseDof = 6.0;

// E[r^2 | |r| < k] / sigma^2 for r ~ N(0, sigma^2): 1 - 2 k phi(k) / (2 Phi(k) - 1).
double TruncatedGaussianVariance(double k) {
  const double inside = std::erf(k / std::sqrt(2.0));
  const double density = std::exp(-0.5 * k * k) / std::sqrt(2.0 * M_PI);
  return inside > 0.0 ? 1.0 - 2.0 * k * density / inside : 1.0;
}

}  // namespace

double RobustScale(double median_squared_mm2, size_t n) {
  const double correction = n > 6 ? 1.0 + 5.0 / (static_cast<double>(n) - 6.0) : 2.0;
  return 1.4826 * correction * std::sqrt(std::max(0.0, median_squared_mm2));
}

double MajorityScale(std::vector<double> abs_residuals, double cut_factor) {
  abs_residuals.erase(std::remove_if(abs_residuals.begin(), abs_residuals.end(),
                                     [](double r) { return !std::isfinite(r); }),
                      abs_residuals.end());
  const size_t n = abs_residuals.size();
  if (n <= static_cast<size_t>(kPoseDof)) return std::numeric_limits<double>::infinity();
  const auto mid = abs_residuals.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(abs_residuals.begin(), mid, abs_residuals.end());
  const double s0 = RobustScale(*mid * *mid, n);
  const double cut = cut_factor * s0;
  double sum2 = 0.0;
  size_t kept = 0;
  for (double r : abs_residuals) {
    if (r <= cut) sum2 += r * r, ++kept;
  }
  if (!(s0 > 0.0) || static_cast<double>(kept) <= kPoseDof) return s0;
  return std::sqrt(sum2 / (static_cast<double>(kept) - kPoseDof) / TruncatedGaussianVariance(cut_factor));
}

double TukeyWeight(double r, double c) {
  const double u = r / c;
  if (!(std::abs(u) < 1.0)) return 0.0;
  const double v = 1.0 - u * u;
  return v * v;
}

}  // namespace cadinspect
