#pragma once
// Test parts with exact closest points: a SurfaceModel made of analytic patches (rectangles,
// cylinder walls, discs, spherical caps), and scans sampled on them with Gaussian noise,
// clutter outliers and a known pose. Used until (and besides) the simulator: its distances
// are exact, so pose errors measure the registration alone.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "acquisition/scan.h"
#include "cad/projection.h"
#include "common/rigid_transform.h"
#include "common/rng.h"
#include "registration/surface_model.h"

namespace cadinspect::testing {

struct Patch {
  enum class Kind { kRectangle, kCylinder, kDisc, kSphereCap };
  Kind kind = Kind::kRectangle;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // rectangle corner / axis base / centre
  Eigen::Vector3d a = Eigen::Vector3d::UnitX();      // rectangle u direction; cylinder/disc/cap axis
  Eigen::Vector3d b = Eigen::Vector3d::UnitY();      // rectangle v direction
  double size_a = 1.0, size_b = 1.0;                 // rectangle extents; cylinder radius, height
  double radius = 1.0;                               // disc / cap radius
  bool scanned = true;                               // sampled into scans (false: hidden face)
  // Sampling exclusion: points of this patch within exclude_radius of exclude_centre (in the
  // patch plane) are not sampled (where a boss or bump sits on the face).
  Eigen::Vector3d exclude_centre = Eigen::Vector3d::Zero();
  double exclude_radius = 0.0;
  // Scans sample the patch moved this far along its outward normal, mm (a face machined too
  // deep < 0, too high > 0); the surface itself stays nominal.
  double offset_mm = 0.0;

  double Area() const;
  // Closest point on the patch and the unit normal there.
  void Closest(const Eigen::Vector3d& p, Eigen::Vector3d* q, Eigen::Vector3d* n) const;
  Eigen::Vector3d Sample(Rng* rng) const;  // uniform on the patch (before exclusion)
};

// The rectangle corner + u a + v b, u in [0, sa], v in [0, sb]; outward normal a x b.
Patch Rect(const Eigen::Vector3d& corner, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double sa, double sb,
           bool scanned = true);

class AnalyticSurface : public SurfaceModel {
 public:
  explicit AnalyticSurface(std::vector<Patch> patches) : patches_(std::move(patches)) {}
  void Closest(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
               std::vector<SurfacePoint>* out) const override;
  Eigen::AlignedBox3d BoundingBox() const override;
  std::vector<Eigen::Vector3d> SamplePoints(size_t count, uint64_t seed) const override;
  int NumFaces() const override { return static_cast<int>(patches_.size()); }
  const std::vector<Patch>& patches() const { return patches_; }

 private:
  std::vector<Patch> patches_;
};

// A 120 x 80 x 40 mm block centred at the origin (bottom hidden), with a cylindrical boss
// (r 12, h 15) on top at (30, 15) and a hemispherical bump (r 10) on the +x side at
// (y, z) = (-20, 0): no proper symmetry, all 6 DOF observable.
AnalyticSurface MakeBracket();
// The bare block (symmetry group: the identity and the three 180-degree turns about x, y, z).
AnalyticSurface MakeBlock();
// Only the block's top face (3 DOF unobservable) / a cylinder wall of r 20, h 60 (2 DOF).
AnalyticSurface MakePlaneOnly();
AnalyticSurface MakeCylinderOnly();
// A sphere of radius 50 (a different part).
AnalyticSurface MakeBall();

struct ScanSpec {
  size_t surface_points = 20000;
  double sigma_mm = 0.025;         // isotropic Gaussian noise
  double outlier_fraction = 0.0;   // of the whole scan: fixture plate, clutter blob, uniform
  RigidTransform scan_from_cad;    // pose the scan is expressed in
};
// Appends count clutter points around box (CAD frame): 40 % a fixture plate at the box's
// bottom outside its footprint (noise sigma_mm), 30 % a solid object beside its +x side, 30 %
// uniform in the box enlarged by 20 %.
void AddClutter(const Eigen::AlignedBox3d& box, size_t count, double sigma_mm, Rng* rng,
                std::vector<Eigen::Vector3d>* points);

// Samples the scanned patches area-weighted, adds noise and outliers, maps by scan_from_cad.
// *is_outlier (optional) marks the outliers.
Scan MakeScan(const AnalyticSurface& part, const ScanSpec& spec, Rng* rng,
              std::vector<bool>* is_outlier = nullptr);

// A scan of a real CAD model: surface_points area-sampled on the tessellation, projected onto
// the exact faces and moved by N(0, sigma_mm) along the normal, plus AddClutter outliers to
// make outlier_fraction of the scan, in the CAD frame (map it yourself). exact_points /
// exact_normals (optional) receive further noise-free surface samples (a reference cloud).
Scan SampleExactScan(const CadProjector& projector, size_t surface_points, double sigma_mm,
                     double outlier_fraction, Rng* rng, size_t exact_count = 0,
                     std::vector<Eigen::Vector3d>* exact_points = nullptr,
                     std::vector<Eigen::Vector3d>* exact_normals = nullptr);

// A random rotation of angle_deg about a random axis with a translation of norm shift_mm.
RigidTransform RandomPerturbation(double angle_deg, double shift_mm, Rng* rng);
// A uniformly random rotation (any angle) with a translation of norm shift_mm.
RigidTransform RandomPose(double shift_mm, Rng* rng);

}  // namespace cadinspect::testing
