#pragma once
// Headless colour-map images: a small z-buffered orthographic rasteriser that draws the CAD
// triangles shaded grey and the scan points coloured by deviation on top ("Visual system for fast
// and automated inspection of 3D parts" §6, Fig. 6 and 8; docs/references.md), a colour-bar legend
// with units, an axis triad, and "whiskers" (point → foot point segments magnified by a stated
// factor, the paper's "Affic de Segments"). No display, no GPU: OpenCV core/imgproc draws lines and
// text and encodes PNG, in render.cpp only.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cad/mesh.h"
#include "common/status.h"
#include "reports/colour_scale.h"

namespace cadinspect {

// Row-major 8-bit RGB image.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // width * height * 3

  Rgb At(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {pixels[i], pixels[i + 1], pixels[i + 2]};
  }
  bool empty() const { return width <= 0 || height <= 0; }
};

// Encodes image as PNG (deterministic bytes) into *png.
Status EncodePng(const RgbImage& image, std::vector<uint8_t>* png);
// Writes image as a PNG file atomically.
Status WritePng(const RgbImage& image, const std::string& path);

enum class StandardView { kIso, kTop, kFront, kCloseUp };
const char* ToString(StandardView view);  // "iso", "top", "front", "closeup"
bool FromString(const std::string& text, StandardView* view);

// What is drawn: everything in the CAD frame. Spans are views on the caller's arrays.
struct ColourMapScene {
  const Mesh* mesh = nullptr;                    // CAD tessellation (may be null)
  std::span<const Eigen::Vector3d> points;       // #P points in the CAD frame, mm
  std::span<const double> deviation_mm;          // #P signed deviations; NaN = no data (grey)
  std::span<const Eigen::Vector3d> foot_points;  // #P closest points on the CAD, or empty
  std::span<const int> point_face_id;            // #P face id (0 = none), or empty
  // Indices of the points to draw (ascending), or empty for all: a face's close-up passes
  // its own points instead of filtering a million.
  std::span<const size_t> subset;
};

// Orthographic camera: screen x grows along right, screen y grows against up, depth along
// the viewing direction (smaller = nearer the viewer).
struct ViewCamera {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // CAD point at the image centre, mm
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();   // unit
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();      // unit
  Eigen::Vector3d forward = -Eigen::Vector3d::UnitZ();  // unit viewing direction
  double pixels_per_mm = 1.0;
  double centre_x_px = 0.0;  // where centre lands on the image
  double centre_y_px = 0.0;

  // Pixel coordinates (x, y) and depth (mm) of a CAD point.
  Eigen::Vector3d Project(const Eigen::Vector3d& p_in_cad) const;
};

// Which view to draw and what to annotate.
struct ViewSpec {
  StandardView view = StandardView::kIso;
  // Close-up only: the CAD point at the image centre, the half-width of the visible square
  // (mm) and the viewing direction (unit, pointing from the viewer into the part).
  Eigen::Vector3d centre_in_cad = Eigen::Vector3d::Zero();
  double half_width_mm = 10.0;
  Eigen::Vector3d view_direction = Eigen::Vector3d(-1, -1, -1).normalized();
  // > 0: only points of this face are drawn and its triangles are tinted; 0: all points.
  int only_face_id = 0;
  // Points (indices into the scene) that get a whisker foot point → foot + factor × (p − foot).
  std::vector<size_t> whisker_points;
  double whisker_factor = 20.0;
  // Points (indices) marked with a ring, e.g. the worst point of a face.
  std::vector<size_t> marked_points;
  // Drawn top-left (ASCII).
  std::string title;
};

struct RenderOptions {
  int width_px = 960;   // image width incl. legend, px
  int height_px = 640;  // image height, px
  int legend_width_px = 150;  // strip on the right for the colour bar (0 = no legend)
  int point_radius_px = 1;    // points are (2r+1)^2 squares
  // At most this many points are drawn; beyond, a deterministic stride subsample (every k-th
  // point in input order) keeps image time bounded on million-point scans.
  size_t max_points = 400000;
  // A point is visible when it is at most this much behind the CAD surface drawn at its
  // pixel (mm): points inside the material (negative deviation) must still show, points on
  // the hidden side of the part must not. <= 0: 1.5 % of the scene's bounding-box diagonal.
  double surface_depth_tolerance_mm = 0.0;
  int margin_px = 16;  // free border around the fitted scene, px
  bool draw_axes = true;  // axis triad bottom-left
  Rgb background{255, 255, 255};

  bool Check(std::string* error) const;
};

struct RenderedView {
  RgbImage image;
  ViewCamera camera;
  size_t points_drawn = 0;   // points that reached at least one pixel
  size_t points_considered = 0;  // after subsampling and the face filter
};

// Renders scene from spec into *out. Fails (InvalidArgument) on inconsistent array sizes or
// invalid options; an empty scene gives a blank image with its legend.
Status RenderColourMap(const ColourMapScene& scene, const ColourScale& scale, const ViewSpec& spec,
                       const RenderOptions& options, RenderedView* out);

// Camera of a view for a scene (exposed for tests and for the GUI's matching viewpoints).
ViewCamera MakeCamera(const ColourMapScene& scene, const ViewSpec& spec, const RenderOptions& options);

// Width and height (mm) of the scene's bounding box seen from a standard view: lets a caller
// size an image to the part's aspect ratio.
Eigen::Vector2d ProjectedExtentMm(const ColourMapScene& scene, const ViewSpec& spec);

// Unit outward normal of face_id near a point: area-weighted mean of the face's triangle
// normals within radius_mm of at (all the face's triangles when none is that close).
// Zero vector when the mesh has no triangle of that face.
Eigen::Vector3d LocalFaceNormal(const Mesh& mesh, int face_id, const Eigen::Vector3d& at, double radius_mm);

// Draws a vertical colour bar for scale (one block per step, edge values, "mm") into the
// rectangle [x0, x0 + w) x [y0, y0 + h) of image.
void DrawColourBar(const ColourScale& scale, int x0, int y0, int w, int h, RgbImage* image);

}  // namespace cadinspect
