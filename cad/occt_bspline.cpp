#include "cad/occt_bspline.h"

#include <Geom_BSplineSurface.hxx>
#include <Geom_Surface.hxx>
#include <TColStd_Array1OfReal.hxx>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace cadinspect {

void MakeClamped(const BSplineHandle& b) {
  if (b->IsUPeriodic()) b->SetUNotPeriodic();
  if (b->IsVPeriodic()) b->SetVNotPeriodic();
  const TColStd_Array1OfReal& ku = b->UKnotSequence();
  const TColStd_Array1OfReal& kv = b->VKnotSequence();
  const bool clamped = ku(ku.Lower()) == ku(ku.Lower() + b->UDegree()) &&
                       ku(ku.Upper()) == ku(ku.Upper() - b->UDegree()) &&
                       kv(kv.Lower()) == kv(kv.Lower() + b->VDegree()) &&
                       kv(kv.Upper()) == kv(kv.Upper() - b->VDegree());
  if (clamped) return;
  // SetNotPeriodic leaves unclamped ends; Segment on the own bounds clamps them without
  // changing the parameters.
  double u1, u2, v1, v2;
  b->Bounds(u1, u2, v1, v2);
  b->Segment(u1, u2, v1, v2);
}

void AlignPeriods(const Geom_Surface& surf, double u1, double v1, const BSplineHandle& b) {
  double bu1, bu2, bv1, bv2;
  b->Bounds(bu1, bu2, bv1, bv2);
  for (const bool along_u : {true, false}) {
    const bool periodic = along_u ? surf.IsUPeriodic() : surf.IsVPeriodic();
    if (!periodic) continue;
    const double period = along_u ? surf.UPeriod() : surf.VPeriod();
    const double shift = along_u ? u1 - bu1 : v1 - bv1;
    const double periods = shift / period;
    if (std::abs(shift) < 1e-12 * period || std::abs(periods - std::round(periods)) > 1e-6)
      continue;
    TColStd_Array1OfReal knots = along_u ? b->UKnots() : b->VKnots();
    for (double& k : knots) k += std::round(periods) * period;
    if (along_u) b->SetUKnots(knots);
    else b->SetVKnots(knots);
  }
}

void ExtendU(const BSplineHandle& b, double u1, double u2) {
  const int p = b->UDegree();
  const bool rational = b->IsURational() || b->IsVRational();
  for (const bool at_end : {false, true}) {
    double lo, hi, v_lo, v_hi;
    b->Bounds(lo, hi, v_lo, v_hi);
    const double to = at_end ? u2 : u1;
    if (at_end ? !(to > hi) : !(to < lo)) continue;
    const int knots = b->NbUKnots();
    if (knots > 2) b->IncreaseUMultiplicity(at_end ? knots - 1 : 2, p);
    const double k_end = b->UKnot(at_end ? knots : 1), k_inner = b->UKnot(at_end ? knots - 1 : 2);
    // The Bezier span runs from k_inner (t = 0) to k_end (t = 1); the longer piece to t > 1.
    const double t = (to - k_inner) / (k_end - k_inner);
    const int rows = b->NbUPoles();
    // Row of the span's i-th pole counted from the inner side.
    const auto row = [&](int i) { return at_end ? rows - p + i : p + 1 - i; };
    std::vector<Eigen::Vector4d> h(static_cast<size_t>(p) + 1), out(h.size());
    for (int j = 1; j <= b->NbVPoles(); ++j) {
      for (int i = 0; i <= p; ++i) {
        const gp_Pnt& q = b->Pole(row(i), j);
        const double w = rational ? b->Weight(row(i), j) : 1.0;
        h[i] = Eigen::Vector4d(w * q.X(), w * q.Y(), w * q.Z(), w);
      }
      // de Casteljau at t: the first point of each level is a pole of the piece over [0, t].
      for (int level = 0; level <= p; ++level) {
        out[level] = h[0];
        for (int i = 0; i < p - level; ++i) h[i] = (1.0 - t) * h[i] + t * h[i + 1];
      }
      for (int i = 0; i <= p; ++i) {
        const Eigen::Vector4d& q = out[i];
        if (rational) b->SetPole(row(i), j, gp_Pnt(q.x() / q.w(), q.y() / q.w(), q.z() / q.w()), q.w());
        else b->SetPole(row(i), j, gp_Pnt(q.x(), q.y(), q.z()));
      }
    }
    b->SetUKnot(at_end ? knots : 1, to);
  }
}

void ExtendV(const BSplineHandle& b, double v1, double v2) {
  b->ExchangeUV();
  ExtendU(b, v1, v2);
  b->ExchangeUV();
}

BSplineHandle BSplineCoveringRange(const Geom_BSplineSurface& bs, double u1, double u2, double v1,
                                   double v2) {
  BSplineHandle copy = BSplineHandle::DownCast(bs.Copy());
  double a, b, c, d;
  copy->Bounds(a, b, c, d);
  const double eps = 1e-9 * std::max({1.0, b - a, d - c});
  const bool u_inside = u1 >= a - eps && u2 <= b + eps;
  const bool v_inside = v1 >= c - eps && v2 <= d + eps;
  // Non-periodic directions are cut to their knots at most (they are continued below).
  const bool extend_u = !u_inside && !bs.IsUPeriodic(), extend_v = !v_inside && !bs.IsVPeriodic();
  const double cut_u1 = extend_u ? std::max(u1, a) : u1, cut_u2 = extend_u ? std::min(u2, b) : u2;
  const double cut_v1 = extend_v ? std::max(v1, c) : v1, cut_v2 = extend_v ? std::min(v2, d) : v2;
  if ((!u_inside && !extend_u) || (!v_inside && !extend_v)) {
    // A periodic surface used beyond its first period: cut the face's own range out.
    copy->Segment(cut_u1, cut_u2, cut_v1, cut_v2);
    MakeClamped(copy);
    AlignPeriods(bs, u1, v1, copy);
  }
  MakeClamped(copy);
  if (extend_u) ExtendU(copy, u1, u2);
  if (extend_v) ExtendV(copy, v1, v2);
  return copy;
}

}  // namespace cadinspect
