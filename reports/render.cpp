#include "reports/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <png.h>

#include "common/atomic_file.h"
#include "common/number_format.h"

namespace cadinspect {
namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();
constexpr int kTitleHeightPx = 26;
const Rgb kInk{25, 25, 25};

cv::Scalar ToScalar(const Rgb& c) { return cv::Scalar(c.r, c.g, c.b); }

void PutText(cv::Mat& m, const std::string& text, int x, int y, double scale, const Rgb& colour,
             int thickness = 1) {
  cv::putText(m, text, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, scale, ToScalar(colour), thickness,
              cv::LINE_AA);
}

int TextWidth(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline).width;
}

// Decimals that show the band limits and display limits exactly enough (at least 3).
int LegendDecimals(const ColourScale& scale) {
  const ColourScaleOptions& o = scale.options();
  const double width = o.mode == ColourScaleMode::kThreshold ? 1.0 : (o.upper_mm - o.lower_mm);
  int decimals = 3;
  while (decimals < 5 && width < 0.02 * std::pow(10.0, 3 - decimals)) ++decimals;
  return decimals;
}

Eigen::AlignedBox3d SceneBox(const ColourMapScene& scene) {
  Eigen::AlignedBox3d box;
  if (scene.mesh) {
    for (const Eigen::Vector3d& v : scene.mesh->vertices) box.extend(v);
  }
  // A close-up of a face draws only its subset: the box of a million other points is not
  // needed (and would cost a pass over them per face).
  if (scene.subset.empty()) {
    for (const Eigen::Vector3d& p : scene.points) {
      if (p.allFinite()) box.extend(p);
    }
  } else {
    for (size_t i : scene.subset) {
      if (i < scene.points.size() && scene.points[i].allFinite()) box.extend(scene.points[i]);
    }
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  return box;
}

// Viewing direction and up vector of a standard view; the iso view looks from the
// front-right-top corner (+x, -y, +z) at the part, z up.
void ViewAxes(const ViewSpec& spec, Eigen::Vector3d* forward, Eigen::Vector3d* up_hint) {
  switch (spec.view) {
    case StandardView::kIso:
      *forward = Eigen::Vector3d(-1, 1, -1).normalized();
      *up_hint = Eigen::Vector3d::UnitZ();
      return;
    case StandardView::kTop:
      *forward = -Eigen::Vector3d::UnitZ();
      *up_hint = Eigen::Vector3d::UnitY();
      return;
    case StandardView::kFront:
      *forward = Eigen::Vector3d::UnitY();
      *up_hint = Eigen::Vector3d::UnitZ();
      return;
    case StandardView::kCloseUp: {
      Eigen::Vector3d f = spec.view_direction;
      if (!(f.norm() > 1e-12) || !f.allFinite()) f = Eigen::Vector3d(-1, 1, -1);
      *forward = f.normalized();
      *up_hint = std::fabs(forward->z()) > 0.95 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
      return;
    }
  }
}

}  // namespace

Status EncodePng(const RgbImage& image, std::vector<uint8_t>* png) {
  if (image.empty() || image.pixels.size() != static_cast<size_t>(image.width) * image.height * 3)
    return Status::InvalidArgument("EncodePng: image is empty or its pixel buffer has the wrong size");
  // libpng's simplified API: a first call sizes the buffer, the second fills it.
  png_image header{};
  header.version = PNG_IMAGE_VERSION;
  header.width = static_cast<png_uint_32>(image.width);
  header.height = static_cast<png_uint_32>(image.height);
  header.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (png_image_write_to_memory(&header, nullptr, &size, 0, image.pixels.data(), 0, nullptr) != 0) {
    png->resize(size);
    if (png_image_write_to_memory(&header, png->data(), &size, 0, image.pixels.data(), 0, nullptr) != 0) {
      png->resize(size);
      return Status::Ok();
    }
  }
  const std::string message = std::string("EncodePng: libpng could not encode the image: ") + header.message;
  png_image_free(&header);
  return Status::Internal(message);
}

Status WritePng(const RgbImage& image, const std::string& path) {
  std::vector<uint8_t> png;
  Status status = EncodePng(image, &png);
  if (!status.ok()) return status;
  return WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

const char* ToString(StandardView view) {
  switch (view) {
    case StandardView::kIso: return "iso";
    case StandardView::kTop: return "top";
    case StandardView::kFront: return "front";
    case StandardView::kCloseUp: return "closeup";
  }
  return "iso";
}

bool FromString(const std::string& text, StandardView* view) {
  for (StandardView v : {StandardView::kIso, StandardView::kTop, StandardView::kFront, StandardView::kCloseUp}) {
    if (text == ToString(v)) {
      *view = v;
      return true;
    }
  }
  return false;
}

bool RenderOptions::Check(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = "RenderOptions::" + m;
    return false;
  };
  if (width_px < 64 || width_px > 8192) return fail("width_px = " + std::to_string(width_px) + ", must be in [64, 8192]");
  if (height_px < 64 || height_px > 8192)
    return fail("height_px = " + std::to_string(height_px) + ", must be in [64, 8192]");
  if (legend_width_px < 0 || legend_width_px > width_px / 2)
    return fail("legend_width_px = " + std::to_string(legend_width_px) + ", must be in [0, width_px / 2]");
  if (point_radius_px < 0 || point_radius_px > 8)
    return fail("point_radius_px = " + std::to_string(point_radius_px) + ", must be in [0, 8]");
  if (max_points < 1) return fail("max_points = 0, must be >= 1");
  if (!std::isfinite(surface_depth_tolerance_mm))
    return fail("surface_depth_tolerance_mm must be finite (<= 0 selects the automatic value)");
  if (margin_px < 0 || 4 * margin_px >= std::min(width_px - legend_width_px, height_px))
    return fail("margin_px = " + std::to_string(margin_px) + ", must be >= 0 and leave room for the scene");
  return true;
}

Eigen::Vector3d ViewCamera::Project(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - centre;
  return {centre_x_px + pixels_per_mm * d.dot(right), centre_y_px - pixels_per_mm * d.dot(up), d.dot(forward)};
}

ViewCamera MakeCamera(const ColourMapScene& scene, const ViewSpec& spec, const RenderOptions& options) {
  ViewCamera cam;
  Eigen::Vector3d up_hint = Eigen::Vector3d::UnitZ();
  ViewAxes(spec, &cam.forward, &up_hint);
  cam.up = (up_hint - up_hint.dot(cam.forward) * cam.forward).normalized();
  cam.right = cam.forward.cross(cam.up);
  const int scene_w = options.width_px - options.legend_width_px;
  const int scene_h = options.height_px - kTitleHeightPx;
  cam.centre_x_px = 0.5 * scene_w;
  cam.centre_y_px = kTitleHeightPx + 0.5 * scene_h;
  const double avail_w = scene_w - 2.0 * options.margin_px;
  const double avail_h = scene_h - 2.0 * options.margin_px;
  if (spec.view == StandardView::kCloseUp) {
    cam.centre = spec.centre_in_cad;
    cam.pixels_per_mm = std::min(avail_w, avail_h) / (2.0 * std::max(spec.half_width_mm, 1e-6));
    return cam;
  }
  cam.centre = SceneBox(scene).center();
  const Eigen::Vector2d extent = ProjectedExtentMm(scene, spec);
  cam.pixels_per_mm = std::min(avail_w / std::max(extent.x(), 1e-9), avail_h / std::max(extent.y(), 1e-9));
  return cam;
}

Eigen::Vector2d ProjectedExtentMm(const ColourMapScene& scene, const ViewSpec& spec) {
  Eigen::Vector3d forward = -Eigen::Vector3d::UnitZ(), up_hint = Eigen::Vector3d::UnitZ();
  ViewAxes(spec, &forward, &up_hint);
  const Eigen::Vector3d up = (up_hint - up_hint.dot(forward) * forward).normalized();
  const Eigen::Vector3d right = forward.cross(up);
  const Eigen::AlignedBox3d box = SceneBox(scene);
  double ext_x = 0.0, ext_y = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d d = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)) - box.center();
    ext_x = std::max(ext_x, std::fabs(d.dot(right)));
    ext_y = std::max(ext_y, std::fabs(d.dot(up)));
  }
  return {2.0 * ext_x, 2.0 * ext_y};
}

Eigen::Vector3d LocalFaceNormal(const Mesh& mesh, int face_id, const Eigen::Vector3d& at, double radius_mm) {
  Eigen::Vector3d near_sum = Eigen::Vector3d::Zero(), all_sum = Eigen::Vector3d::Zero();
  if (mesh.triangle_face_id.size() != mesh.triangles.size()) return near_sum;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.triangle_face_id[t] != face_id) continue;
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d centroid = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
    const Eigen::Vector3d weighted = mesh.TriangleNormal(t) * mesh.TriangleArea(t);
    all_sum += weighted;
    if ((centroid - at).norm() <= radius_mm) near_sum += weighted;
  }
  const Eigen::Vector3d& sum = near_sum.norm() > 0.0 ? near_sum : all_sum;
  return sum.norm() > 0.0 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d::Zero();
}

void DrawColourBar(const ColourScale& scale, int x0, int y0, int w, int h, RgbImage* image) {
  cv::Mat m(image->height, image->width, CV_8UC3, image->pixels.data());
  const std::vector<ColourStep>& steps = scale.steps();
  const int decimals = LegendDecimals(scale);
  PutText(m, "Deviation", x0 + 4, y0 + 14, 0.45, kInk);
  PutText(m, "[mm]", x0 + 4, y0 + 32, 0.45, kInk);
  const int bar_x = x0 + 6, bar_w = 20;
  const int top = y0 + 46;
  const int no_data_h = 16;
  const int bar_h = h - (top - y0) - no_data_h - 30;
  if (bar_h < 20 || steps.empty()) return;
  const int n = static_cast<int>(steps.size());
  // Most positive on top, as on a deviation axis.
  for (int i = 0; i < n; ++i) {
    const int yb = top + (n - i) * bar_h / n;
    const int yt = top + (n - 1 - i) * bar_h / n;
    cv::rectangle(m, cv::Point(bar_x, yt), cv::Point(bar_x + bar_w - 1, yb - 1), ToScalar(steps[i].colour), cv::FILLED);
  }
  cv::rectangle(m, cv::Point(bar_x - 1, top - 1), cv::Point(bar_x + bar_w, top + bar_h), ToScalar(kInk), 1);
  const ColourScaleOptions& o = scale.options();
  for (int i = 1; i < n; ++i) {
    const double edge = steps[i].lower_mm;
    const int y = top + (n - i) * bar_h / n;
    const bool band_limit = o.mode == ColourScaleMode::kThreshold || edge == o.lower_mm || edge == o.upper_mm;
    cv::line(m, cv::Point(bar_x + bar_w, y), cv::Point(bar_x + bar_w + (band_limit ? 9 : 4), y), ToScalar(kInk),
             band_limit ? 2 : 1);
    PutText(m, FormatSignedMm(edge, decimals), bar_x + bar_w + 12, y + 5, 0.42, kInk);
  }
  const int nd_y = top + bar_h + 10;
  cv::rectangle(m, cv::Point(bar_x, nd_y), cv::Point(bar_x + bar_w - 1, nd_y + no_data_h - 1),
                ToScalar(scale.no_data_colour()), cv::FILLED);
  PutText(m, "no data", bar_x + bar_w + 8, nd_y + 12, 0.42, kInk);
}

Status RenderColourMap(const ColourMapScene& scene, const ColourScale& scale, const ViewSpec& spec,
                       const RenderOptions& options, RenderedView* out) {
  std::string error;
  if (!options.Check(&error)) return Status::InvalidArgument(error);
  const size_t np = scene.points.size();
  if (scene.deviation_mm.size() != np || (!scene.foot_points.empty() && scene.foot_points.size() != np) ||
      (!scene.point_face_id.empty() && scene.point_face_id.size() != np))
    return Status::InvalidArgument("RenderColourMap: deviation_mm, foot_points and point_face_id must have one entry per point");
  for (size_t i : spec.whisker_points) {
    if (i >= np) return Status::InvalidArgument("RenderColourMap: whisker point index out of range");
  }
  for (size_t i : spec.marked_points) {
    if (i >= np) return Status::InvalidArgument("RenderColourMap: marked point index out of range");
  }
  for (size_t i : scene.subset) {
    if (i >= np) return Status::InvalidArgument("RenderColourMap: subset index out of range");
  }
  const int W = options.width_px, H = options.height_px;
  const int scene_w = W - options.legend_width_px;
  RgbImage& img = out->image;
  img.width = W;
  img.height = H;
  img.pixels.assign(static_cast<size_t>(W) * H * 3, 0);
  for (size_t i = 0; i < img.pixels.size(); i += 3) {
    img.pixels[i] = options.background.r;
    img.pixels[i + 1] = options.background.g;
    img.pixels[i + 2] = options.background.b;
  }
  const ViewCamera cam = MakeCamera(scene, spec, options);
  out->camera = cam;
  std::vector<float> tri_z(static_cast<size_t>(W) * H, kFar);
  auto set_pixel = [&img, W](int x, int y, const Rgb& c) {
    uint8_t* px = &img.pixels[(static_cast<size_t>(y) * W + x) * 3];
    px[0] = c.r;
    px[1] = c.g;
    px[2] = c.b;
  };
  const int y_min = kTitleHeightPx;

  // CAD triangles, flat-shaded grey by a head light slightly above and right of the viewer.
  if (scene.mesh) {
    const Mesh& mesh = *scene.mesh;
    const bool have_ids = mesh.triangle_face_id.size() == mesh.triangles.size();
    const Eigen::Vector3d light = (-cam.forward + 0.35 * cam.up + 0.2 * cam.right).normalized();
    std::vector<Eigen::Vector3d> proj(mesh.vertices.size());
    for (size_t v = 0; v < mesh.vertices.size(); ++v) proj[v] = cam.Project(mesh.vertices[v]);
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Eigen::Vector3i& tri = mesh.triangles[t];
      const Eigen::Vector3d &a = proj[tri[0]], &b = proj[tri[1]], &c = proj[tri[2]];
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
      const int x1 = std::min(scene_w - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
      const int y0 = std::max(y_min, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
      const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
      if (x0 > x1 || y0 > y1) continue;
      const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      if (std::fabs(area) < 1e-12) continue;
      const double shade = 0.3 + 0.7 * std::fabs(mesh.TriangleNormal(t).dot(light));
      const bool highlighted = spec.only_face_id > 0 && have_ids && mesh.triangle_face_id[t] == spec.only_face_id;
      // Neutral greys only: a tint would read as a deviation colour. Context faces of a
      // close-up are faded so the inspected face stands out.
      const bool faded = spec.only_face_id > 0 && !highlighted;
      const uint8_t g = static_cast<uint8_t>(std::lround(faded ? 212 + 36 * shade : 95 + 150 * shade));
      const Rgb colour{g, g, g};
      for (int y = y0; y <= y1; ++y) {
        const double py = y + 0.5;
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5;
          const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
          const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
          const double w2 = 1.0 - w0 - w1;
          if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
          const float z = static_cast<float>(w0 * a.z() + w1 * b.z() + w2 * c.z());
          float& zb = tri_z[static_cast<size_t>(y) * W + x];
          if (z < zb) {
            zb = z;
            set_pixel(x, y, colour);
          }
        }
      }
    }
  }

  // Points: flat colour of the scale (so a pixel's colour is exactly the scale's colour).
  double tolerance = options.surface_depth_tolerance_mm;
  if (tolerance <= 0.0) tolerance = 0.015 * SceneBox(scene).diagonal().norm();
  const bool filter = spec.only_face_id > 0 && !scene.point_face_id.empty();
  const size_t count = scene.subset.empty() ? np : scene.subset.size();
  auto index_at = [&scene](size_t k) { return scene.subset.empty() ? k : scene.subset[k]; };
  size_t candidates = 0;
  if (filter) {
    for (size_t k = 0; k < count; ++k) candidates += scene.point_face_id[index_at(k)] == spec.only_face_id;
  } else {
    candidates = count;
  }
  const size_t stride = std::max<size_t>(1, (candidates + options.max_points - 1) / options.max_points);
  std::vector<float> pt_z(static_cast<size_t>(W) * H, kFar);
  const int r = options.point_radius_px;
  auto draw_point = [&](size_t i, bool force) {
    const Eigen::Vector3d s = cam.Project(scene.points[i]);
    if (!s.allFinite()) return false;
    const int cx = static_cast<int>(std::floor(s.x())), cy = static_cast<int>(std::floor(s.y()));
    if (cx + r < 0 || cx - r >= scene_w || cy + r < y_min || cy - r >= H) return false;
    const Rgb colour = scale.Colour(scene.deviation_mm[i]);
    const float z = static_cast<float>(s.z());
    bool any = false;
    for (int y = std::max(y_min, cy - r); y <= std::min(H - 1, cy + r); ++y) {
      for (int x = std::max(0, cx - r); x <= std::min(scene_w - 1, cx + r); ++x) {
        const size_t k = static_cast<size_t>(y) * W + x;
        if (!force && (z > tri_z[k] + tolerance || z >= pt_z[k])) continue;
        pt_z[k] = std::min(pt_z[k], z);
        set_pixel(x, y, colour);
        any = true;
      }
    }
    return any;
  };
  size_t considered = 0, drawn = 0, seen = 0;
  for (size_t k = 0; k < count; ++k) {
    const size_t i = index_at(k);
    if (filter && scene.point_face_id[i] != spec.only_face_id) continue;
    if (seen++ % stride != 0) continue;
    ++considered;
    drawn += draw_point(i, false);
  }
  out->points_considered = considered;
  out->points_drawn = drawn;

  cv::Mat m(H, W, CV_8UC3, img.pixels.data());
  const cv::Rect scene_rect(0, y_min, scene_w, H - y_min);
  cv::Mat scene_m = m(scene_rect);
  auto to_scene = [&](const Eigen::Vector3d& s) {
    return cv::Point2d(s.x(), s.y() - y_min);
  };
  // Whiskers: from the foot point along the deviation, magnified.
  if (!scene.foot_points.empty()) {
    for (size_t i : spec.whisker_points) {
      const Eigen::Vector3d& foot = scene.foot_points[i];
      const Eigen::Vector3d tip = foot + spec.whisker_factor * (scene.points[i] - foot);
      const Eigen::Vector3d a = cam.Project(foot), b = cam.Project(tip);
      if (!a.allFinite() || !b.allFinite()) continue;
      constexpr int kShift = 4;  // sub-pixel line end points
      auto fixed = [](const cv::Point2d& p) { return cv::Point(cvRound(p.x * 16), cvRound(p.y * 16)); };
      cv::line(scene_m, fixed(to_scene(a)), fixed(to_scene(b)), ToScalar(kInk), 1, cv::LINE_AA, kShift);
      cv::circle(scene_m, fixed(to_scene(b)), 2 * 16, ToScalar(scale.Colour(scene.deviation_mm[i])), cv::FILLED,
                 cv::LINE_AA, kShift);
    }
  }
  for (size_t i : spec.marked_points) {
    draw_point(i, true);
    const Eigen::Vector3d s = cam.Project(scene.points[i]);
    if (!s.allFinite()) continue;
    const cv::Point c(cvRound(s.x()), cvRound(s.y() - y_min));
    cv::circle(scene_m, c, 9, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
    cv::circle(scene_m, c, 9, ToScalar(kInk), 1, cv::LINE_AA);
  }
  if (options.draw_axes) {
    const cv::Point origin(34, H - y_min - 34);
    const char* names[3] = {"X", "Y", "Z"};
    const Rgb colours[3] = {{200, 30, 30}, {20, 140, 40}, {30, 60, 200}};
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(a);
      const cv::Point tip(origin.x + cvRound(24 * e.dot(cam.right)), origin.y - cvRound(24 * e.dot(cam.up)));
      cv::arrowedLine(scene_m, origin, tip, ToScalar(colours[a]), 2, cv::LINE_AA, 0, 0.25);
      PutText(scene_m, names[a], tip.x + (tip.x >= origin.x ? 3 : -12), tip.y + (tip.y >= origin.y ? 12 : -2), 0.42,
              colours[a]);
    }
  }
  if (!spec.title.empty()) {  // shortened to the scene's width so it never runs into the legend
    std::string title = spec.title;
    while (title.size() > 4 && TextWidth(title, 0.55) > scene_w - 16) title = title.substr(0, title.size() - 4) + "...";
    PutText(m, title, 8, 18, 0.55, kInk);
  }
  if (!spec.whisker_points.empty() && !scene.foot_points.empty()) {
    char note_buf[64];
    std::snprintf(note_buf, sizeof(note_buf), "whiskers magnified x%g", spec.whisker_factor);
    const std::string note = note_buf;
    PutText(m, note, scene_w - TextWidth(note, 0.42) - 8, H - 10, 0.42, kInk);
  }
  if (options.legend_width_px > 0) DrawColourBar(scale, scene_w, 4, options.legend_width_px, H - 8, &img);
  return Status::Ok();
}

}  // namespace cadinspect
