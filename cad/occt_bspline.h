#pragma once
// OpenCASCADE B-spline surfaces put in the form NurbsSurface takes (non-periodic, clamped knot
// vectors) over exactly the parameter range a face uses, without changing the surface.

class Geom_BSplineSurface;  // OpenCASCADE; the headers stay out of ours
class Geom_Surface;
namespace opencascade {
template <class T>
class handle;
}

namespace cadinspect {

using BSplineHandle = opencascade::handle<Geom_BSplineSurface>;

// Non-periodic with clamped knot vectors (end knots of multiplicity degree + 1), the
// parameters unchanged.
void MakeClamped(const BSplineHandle& b);

// Trimming or segmenting a periodic surface may move the range by whole periods (u1 = -1 comes
// back as 2 pi - 1): shifts b's knots back by whole periods of surf (the surface b was made
// from) so that b's range starts at the face's own u1 / v1 (those of its pcurves and
// tessellation).
void AlignPeriods(const Geom_Surface& surf, double u1, double v1,
                  const BSplineHandle& b);

// Continues clamped b along u beyond its knot range to [u1, u2] (a side already inside is left
// as it is): each end span's polynomial (homogeneous, when rational) is kept and only its
// parameter interval grows, which is what OpenCASCADE evaluates beyond the knots. The end span
// becomes a Bezier patch first (its inner knot raised to full multiplicity), then de Casteljau
// subdivision at t > 1 gives the poles of the longer piece.
void ExtendU(const BSplineHandle& b, double u1, double u2);
// The same along v.
void ExtendV(const BSplineHandle& b, double v1, double v2);

// A copy of the native B-spline bs (the face's own surface) as NurbsSurface needs it, covering
// the face's range [u1, u2] x [v1, v2] in the face's own parameters: a periodic direction used
// beyond its first period is cut to the range; a non-periodic direction keeps its knots and is
// continued (ExtendU / ExtendV) where the face's pcurves reach past them (real models overshoot
// by 1e-9 to 1e-6 of the range). Throws Standard_Failure when OpenCASCADE does.
BSplineHandle BSplineCoveringRange(const Geom_BSplineSurface& bs, double u1, double u2,
                                                 double v1, double v2);

}  // namespace cadinspect
