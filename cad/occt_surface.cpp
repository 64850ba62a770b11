#include "cad/occt_surface.h"

#include <BinTools_OStream.hxx>
#include <BinTools_SurfaceSet.hxx>
#include <Geom_Surface.hxx>
#include <Standard_Failure.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <limits>
#include <sstream>

namespace cadinspect {

struct OcctSurface::Impl {
  Handle(Geom_Surface) surface;
  Eigen::AlignedBox2d bounds;
  double period_u = 0.0, period_v = 0.0;
};

namespace {

Eigen::Vector3d ToEigen(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

}  // namespace

OcctSurface::OcctSurface(const Handle(Geom_Surface)& surface) {
  auto impl = std::make_shared<Impl>();
  impl->surface = surface;
  double u1, u2, v1, v2;
  surface->Bounds(u1, u2, v1, v2);
  impl->bounds = Eigen::AlignedBox2d(Eigen::Vector2d(u1, v1), Eigen::Vector2d(u2, v2));
  if (surface->IsUPeriodic()) impl->period_u = surface->UPeriod();
  if (surface->IsVPeriodic()) impl->period_v = surface->VPeriod();
  impl_ = std::move(impl);
}

SurfaceDerivatives OcctSurface::Derivatives(double u, double v, int order) const {
  SurfaceDerivatives d;
  try {
    gp_Pnt p;
    gp_Vec su, sv, suu, svv, suv;
    if (order >= 2) {
      impl_->surface->D2(u, v, p, su, sv, suu, svv, suv);
      d.suu = ToEigen(suu.XYZ());
      d.suv = ToEigen(suv.XYZ());
      d.svv = ToEigen(svv.XYZ());
    } else if (order == 1) {
      impl_->surface->D1(u, v, p, su, sv);
    } else {
      impl_->surface->D0(u, v, p);
    }
    d.p = ToEigen(p.XYZ());
    d.su = ToEigen(su.XYZ());
    d.sv = ToEigen(sv.XYZ());
  } catch (const Standard_Failure&) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    d.p = d.su = d.sv = d.suu = d.suv = d.svv = Eigen::Vector3d::Constant(nan);
  }
  return d;
}

Eigen::Vector3d OcctSurface::Evaluate(double u, double v) const { return Derivatives(u, v, 0).p; }

const Eigen::AlignedBox2d& OcctSurface::bounds() const { return impl_->bounds; }
double OcctSurface::period_u() const { return impl_->period_u; }
double OcctSurface::period_v() const { return impl_->period_v; }
std::string OcctSurface::type_name() const { return impl_->surface->DynamicType()->Name(); }
const Handle(Geom_Surface)& OcctSurface::handle() const { return impl_->surface; }

std::string OcctSurface::Serialize() const {
  std::ostringstream bytes(std::ios::binary);
  BinTools_OStream stream(bytes);
  BinTools_SurfaceSet::WriteSurface(impl_->surface, stream);
  return bytes.str();
}

std::optional<OcctSurface> OcctSurface::Deserialize(std::string_view bytes, std::string* error) {
  std::istringstream stream(std::string(bytes), std::ios::binary);
  Handle(Geom_Surface) surface;
  try {
    BinTools_SurfaceSet::ReadSurface(stream, surface);
  } catch (const Standard_Failure& e) {
    if (error) *error = std::string("OpenCASCADE surface record unreadable: ") + e.GetMessageString();
    return std::nullopt;
  }
  if (surface.IsNull() || !stream || stream.peek() != std::char_traits<char>::eof()) {
    if (error) *error = "OpenCASCADE surface record unreadable";
    return std::nullopt;
  }
  return OcctSurface(surface);
}

}  // namespace cadinspect
