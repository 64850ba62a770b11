#pragma once
// Robust scale of residuals and the M-estimator's weight: the noise level of the majority of
// the points, whatever the minority (clutter, a defective face) does (Rousseeuw and Leroy,
// "Robust Regression and Outlier Detection", ch. 5: LMedS scale and its reweighted
// refinement; Tukey's biweight, Beaton and Tukey 1974).

#include <cstddef>
#include <vector>

namespace cadinspect {

// Rousseeuw and Leroy's LMedS scale: s = 1.4826 (1 + 5 / (n - 6)) sqrt(median r^2), n > 6.
double RobustScale(double median_squared_mm2, size_t n);

// The scale of the majority of abs_residuals (unsigned, mm; non-finite entries are ignored):
// s0 = RobustScale of their median, then the RMS of those within cut_factor * s0 with 6
// degrees of freedom removed, divided by the RMS a Gaussian keeps under that cut, so that s
// estimates sigma of Gaussian noise. The median fixes which points count, so s stays at the
// majority's noise while up to half of the points lie anywhere; the inliers' RMS alone would
// grow with them. +inf when fewer than 7 residuals are finite.
double MajorityScale(std::vector<double> abs_residuals, double cut_factor);

// Tukey's biweight (1 - (r / c)^2)^2 for |r| < c, else 0 (c > 0, same unit as r).
double TukeyWeight(double r, double c);

}  // namespace cadinspect
