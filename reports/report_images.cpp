#include "reports/report_images.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "common/number_format.h"

namespace cadinspect {
namespace {

bool IsNonOutlier(PointStatus s) {
  return s == PointStatus::kInBand || s == PointStatus::kAbove || s == PointStatus::kBelow;
}

ColourScaleOptions BandOptions(double lower, double upper, int steps, int in_band) {
  ColourScaleOptions o;
  o.lower_mm = lower;
  o.upper_mm = upper;
  o.steps_per_side = steps;
  o.in_band_steps = in_band;
  const double width = upper - lower;
  o.display_min_mm = lower - 2 * width;
  o.display_max_mm = upper + 2 * width;
  return o;
}

// Largest 1, 2 or 5 times a power of ten not above x (x > 0).
double RoundDown125(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= x * (1 + 1e-9)) return m * p;
  }
  return p;
}

// How far a deviation lies outside the band (<= 0 inside).
double Exceedance(double d, const FaceTolerance& t) { return std::max(d - t.upper_mm, t.lower_mm - d); }

// Bounding box of a face's triangles, or of its points when the mesh has none.
Eigen::AlignedBox3d FaceBox(const Mesh* mesh, const std::vector<std::vector<size_t>>& tris_by_face,
                            const InspectionResult& result, const std::vector<size_t>& points, int face_id) {
  Eigen::AlignedBox3d box;
  if (mesh && static_cast<size_t>(face_id) < tris_by_face.size()) {
    for (size_t t : tris_by_face[static_cast<size_t>(face_id)]) {
      for (int k = 0; k < 3; ++k) box.extend(mesh->vertices[mesh->triangles[t][k]]);
    }
  }
  if (box.isEmpty()) {
    for (size_t i : points) box.extend(result.points[i].p_in_cad);
  }
  return box;
}

}  // namespace

bool ReportImageOptions::Check(std::string* error) const {
  for (const RenderOptions* r : {&overview, &side, &closeup}) {
    if (!r->Check(error)) return false;
  }
  auto fail = [error](const std::string& m) {
    if (error) *error = "ReportImageOptions::" + m;
    return false;
  };
  if (max_points < 1) return fail("max_points = 0, must be >= 1");
  if (whiskers_per_face < 0) return fail("whiskers_per_face must be >= 0");
  if (!std::isfinite(whisker_factor)) return fail("whisker_factor must be finite (<= 0: automatic)");
  ColourScaleOptions scale;
  scale.steps_per_side = steps_per_side;
  scale.in_band_steps = in_band_steps;
  if (!scale.Check(error)) return false;
  return histogram.Check(error);
}

ColourScale FaceColourScale(const FaceResult& face, int steps_per_side, int in_band_steps) {
  const FaceTolerance& t = face.tolerance;
  ColourScaleOptions o = BandOptions(t.lower_mm, t.upper_mm, steps_per_side, in_band_steps);
  const auto [lo, hi] = SuggestDisplayRange(t.lower_mm, t.upper_mm, face.stats.p0_1_mm, face.stats.p99_9_mm);
  o.display_min_mm = lo;
  o.display_max_mm = hi;
  return ColourScale(o);
}

namespace {

// MapBetweenScales on precomputed edge lists (a million points, two scales per face).
double MapBetweenEdges(double d, const std::vector<double>& a, const std::vector<double>& b) {
  if (std::isnan(d)) return d;
  if (a.size() != b.size() || a.empty()) return d;
  if (d <= a.front()) return b.front() - (a.front() - d);
  if (d >= a.back()) return b.back() + (d - a.back());
  const size_t j = static_cast<size_t>(std::upper_bound(a.begin(), a.end(), d) - a.begin()) - 1;
  if (d == a[j]) return b[j];
  return b[j] + (d - a[j]) / (a[j + 1] - a[j]) * (b[j + 1] - b[j]);
}

}  // namespace

double MapBetweenScales(double d, const ColourScale& from, const ColourScale& to) {
  return MapBetweenEdges(d, from.Edges(), to.Edges());
}

std::vector<std::vector<size_t>> PointsByFace(const InspectionResult& result, bool non_outliers_only) {
  std::vector<std::vector<size_t>> by_face(result.faces.size() + 1);
  for (size_t i = 0; i < result.points.size(); ++i) {
    const PointRecord& p = result.points[i];
    if (non_outliers_only && !IsNonOutlier(p.status)) continue;
    const size_t f = p.face_id >= 1 && static_cast<size_t>(p.face_id) <= result.faces.size() ? p.face_id : 0;
    by_face[f].push_back(i);
  }
  return by_face;
}

Status RenderReportImages(const InspectionResult& result, const Mesh* mesh, const ReportImageOptions& options,
                          ReportImages* images) {
  std::string error;
  if (!options.Check(&error)) return Status::InvalidArgument(error);
  const size_t np = result.points.size();
  std::vector<Eigen::Vector3d> points(np), feet(np);
  std::vector<int> face_of(np);
  for (size_t i = 0; i < np; ++i) {
    points[i] = result.points[i].p_in_cad;
    feet[i] = result.points[i].foot_in_cad;
    face_of[i] = result.points[i].face_id;
  }
  const std::vector<std::vector<size_t>> by_face = PointsByFace(result, true);
  const std::vector<std::vector<size_t>> all_by_face = PointsByFace(result, false);
  // Close-ups: raw deviations of non-outliers, grey (NaN) for a face's outliers.
  std::vector<double> face_dev(np, std::nan(""));
  for (size_t f = 1; f < by_face.size(); ++f) {
    for (size_t i : by_face[f]) face_dev[i] = result.points[i].deviation_mm;
  }

  // Per-face scales and the overview's reference band: the band most faces use.
  std::vector<ColourScale> face_scales(result.faces.size());
  std::map<std::pair<double, double>, int> band_votes;
  for (size_t f = 0; f < result.faces.size(); ++f) {
    const FaceResult& face = result.faces[f];
    face_scales[f] = FaceColourScale(face, options.steps_per_side, options.in_band_steps);
    if (face.inspected) ++band_votes[{face.tolerance.lower_mm, face.tolerance.upper_mm}];
  }
  std::pair<double, double> reference{-0.1, 0.1};
  int best = 0;
  for (const auto& [band, votes] : band_votes) {
    if (votes > best) reference = band, best = votes;
  }
  images->overview_scale = ColourScale(
      BandOptions(reference.first, reference.second, options.steps_per_side, options.in_band_steps));

  // Overview deviations: each point against its own face's band, expressed on the reference.
  std::vector<double> overview_dev(np, std::nan(""));
  const std::vector<double> reference_edges = images->overview_scale.Edges();
  for (size_t f = 1; f < by_face.size(); ++f) {
    if (!result.faces[f - 1].inspected) continue;
    const FaceTolerance& t = result.faces[f - 1].tolerance;
    const std::vector<double> edges =
        ColourScale(BandOptions(t.lower_mm, t.upper_mm, options.steps_per_side, options.in_band_steps)).Edges();
    for (size_t i : by_face[f]) overview_dev[i] = MapBetweenEdges(result.points[i].deviation_mm, edges, reference_edges);
  }
  std::vector<std::vector<size_t>> tris_by_face(result.faces.size() + 1);
  if (mesh && mesh->triangle_face_id.size() == mesh->triangles.size()) {
    for (size_t t = 0; t < mesh->triangles.size(); ++t) {
      const int id = mesh->triangle_face_id[t];
      if (id >= 1 && static_cast<size_t>(id) < tris_by_face.size()) tris_by_face[static_cast<size_t>(id)].push_back(t);
    }
  }

  images->faces.clear();
  for (const FaceResult& face : result.faces) {
    if (!face.inspected) continue;
    FaceImages fi;
    fi.face_id = face.id;
    fi.scale = face_scales[static_cast<size_t>(face.id - 1)];
    images->faces.push_back(std::move(fi));
  }

  // Work items: 0..2 the overviews, then one per inspected face.
  const size_t num_items = 3 + images->faces.size();
  std::vector<Status> statuses(num_items);
  tbb::parallel_for(size_t{0}, num_items, [&](size_t item) {
    ColourMapScene scene;
    scene.mesh = mesh;
    scene.points = points;
    scene.foot_points = feet;
    scene.point_face_id = face_of;
    if (item < 3) {
      if (!options.render_overview) return;
      scene.deviation_mm = overview_dev;
      ViewSpec spec;
      RenderOptions ro = item == 0 ? options.overview : options.side;
      ro.max_points = options.max_points;
      spec.view = item == 0 ? StandardView::kIso : item == 1 ? StandardView::kTop : StandardView::kFront;
      if (item > 0) {  // top / front: height from the part's aspect, room for the legend
        const Eigen::Vector2d extent = ProjectedExtentMm(scene, spec);
        const double scene_w = ro.width_px - ro.legend_width_px - 2.0 * ro.margin_px;
        const double wanted = 26 + 2.0 * ro.margin_px + scene_w * extent.y() / std::max(extent.x(), 1e-9);
        ro.height_px = std::clamp(static_cast<int>(std::lround(wanted)), 360, ro.height_px);
      }
      spec.title = std::string(item == 0 ? "Isometric view" : item == 1 ? "Top view (+Z)" : "Front view (-Y)");
      RenderedView& out = item == 0 ? images->iso : item == 1 ? images->top : images->front;
      statuses[item] = RenderColourMap(scene, images->overview_scale, spec, ro, &out);
      return;
    }
    FaceImages& fi = images->faces[item - 3];
    const FaceResult& face = result.faces[static_cast<size_t>(fi.face_id - 1)];
    const std::vector<size_t>& idx = by_face[static_cast<size_t>(fi.face_id)];
    std::vector<double> values;
    values.reserve(idx.size());
    for (size_t i : idx) values.push_back(result.points[i].deviation_mm);
    fi.histogram = ComputeHistogram(values, face.tolerance.lower_mm, face.tolerance.upper_mm, options.histogram);
    if (!options.render_closeups || idx.empty()) return;
    // Worst point: furthest outside (or nearest to leaving) the band; then the whiskers.
    std::vector<size_t> order(idx.begin(), idx.end());
    const size_t k = std::min<size_t>(order.size(), std::max(1, options.whiskers_per_face));
    std::partial_sort(order.begin(), order.begin() + static_cast<long>(k), order.end(), [&](size_t a, size_t b) {
      const double ea = Exceedance(result.points[a].deviation_mm, face.tolerance);
      const double eb = Exceedance(result.points[b].deviation_mm, face.tolerance);
      return ea != eb ? ea > eb : a < b;
    });
    fi.worst_point = order[0];
    fi.worst_deviation_mm = result.points[fi.worst_point].deviation_mm;
    const Eigen::AlignedBox3d box = FaceBox(mesh, tris_by_face, result, idx, fi.face_id);
    fi.half_width_mm = std::max(2.0, 0.35 * box.diagonal().norm());
    ViewSpec spec;
    spec.view = StandardView::kCloseUp;
    spec.centre_in_cad = result.points[fi.worst_point].p_in_cad;
    spec.half_width_mm = fi.half_width_mm;
    Eigen::Vector3d n = mesh ? LocalFaceNormal(*mesh, fi.face_id, spec.centre_in_cad, 0.5 * fi.half_width_mm)
                             : Eigen::Vector3d::Zero();
    const Eigen::Vector3d iso = Eigen::Vector3d(-1, 1, -1).normalized();
    if (n.norm() > 0.5) {
      // Look at the face from 35 degrees off its normal, so whiskers along the normal show.
      Eigen::Vector3d t = iso - iso.dot(n) * n;
      if (t.norm() < 1e-6) t = n.unitOrthogonal();
      const double tilt = 35.0 * M_PI / 180.0;
      spec.view_direction = (-std::cos(tilt) * n + std::sin(tilt) * t.normalized()).normalized();
    } else {
      spec.view_direction = iso;
    }
    spec.only_face_id = fi.face_id;
    spec.whisker_points.assign(order.begin(), order.begin() + static_cast<long>(std::min<size_t>(k, options.whiskers_per_face)));
    spec.marked_points = {fi.worst_point};
    double longest = 0.0;
    for (size_t i : spec.whisker_points) longest = std::max(longest, std::fabs(result.points[i].deviation_mm));
    fi.whisker_factor = options.whisker_factor > 0.0 ? options.whisker_factor
                        : longest > 0.0 ? std::clamp(RoundDown125(0.2 * fi.half_width_mm / longest), 1.0, 1e4)
                                        : 1.0;
    spec.whisker_factor = fi.whisker_factor;
    spec.title = "Face " + std::to_string(fi.face_id) + ", worst " + FormatSignedMm(fi.worst_deviation_mm) + " mm";
    scene.deviation_mm = face_dev;
    scene.subset = all_by_face[static_cast<size_t>(fi.face_id)];
    RenderOptions ro = options.closeup;
    ro.max_points = options.max_points;
    statuses[item] = RenderColourMap(scene, fi.scale, spec, ro, &fi.closeup);
    fi.has_closeup = statuses[item].ok();
  });
  for (const Status& s : statuses) {
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

Status WriteReportImages(const ReportImages& images, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::InvalidInput(dir + ": cannot create directory: " + ec.message());
  const std::pair<const RenderedView*, const char*> overviews[] = {
      {&images.iso, "iso.png"}, {&images.top, "top.png"}, {&images.front, "front.png"}};
  for (const auto& [view, name] : overviews) {
    if (view->image.empty()) continue;
    Status s = WritePng(view->image, dir + "/" + name);
    if (!s.ok()) return s;
  }
  std::vector<int> ids;
  std::vector<Histogram> histograms;
  for (const FaceImages& f : images.faces) {
    const std::string stem = dir + "/face_" + std::to_string(f.face_id);
    if (f.has_closeup) {
      Status s = WritePng(f.closeup.image, stem + ".png");
      if (!s.ok()) return s;
    }
    Status s = WritePng(RenderHistogram(f.histogram, f.scale, 640, 260, "Face " + std::to_string(f.face_id)),
                        stem + "_histogram.png");
    if (!s.ok()) return s;
    ids.push_back(f.face_id);
    histograms.push_back(f.histogram);
  }
  return WriteHistogramsCsv(dir + "/histograms.csv", ids, histograms);
}

}  // namespace cadinspect
