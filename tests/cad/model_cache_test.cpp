#include "cad/model_cache.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tests/cad/occt_test_shapes.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;

CadModel Read(const std::string& path, const std::string& cache_dir, CadReadSummary* summary,
              double chord_mm = 0.0) {
  CadReadOptions options;
  options.cache_dir = cache_dir;
  options.chord_tolerance_mm = chord_mm;
  CadModel model;
  const Status status = ReadCadModel(path, options, &model, summary);
  EXPECT_TRUE(status.ok()) << status.message();
  return model;
}

// A cached model is the read one bit for bit: the same faces, surfaces, trims and mesh.
void ExpectSameModel(const CadModel& a, const CadModel& b) {
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.chord_tolerance_mm, b.chord_tolerance_mm);
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t i = 0; i < a.faces.size(); ++i) {
    const Face& f = a.faces[i];
    const Face& g = b.faces[i];
    SCOPED_TRACE("face " + std::to_string(f.id));
    EXPECT_EQ(f.id, g.id);
    EXPECT_EQ(f.source_id, g.source_id);
    EXPECT_EQ(f.name, g.name);
    EXPECT_EQ(f.type, g.type);
    EXPECT_EQ(f.area_mm2, g.area_mm2);
    EXPECT_EQ(f.bbox.min(), g.bbox.min());
    EXPECT_EQ(f.bbox.max(), g.bbox.max());
    EXPECT_EQ(f.reversed, g.reversed);
    EXPECT_EQ(f.unsupported_reason, g.unsupported_reason);
    EXPECT_EQ(f.uv_domain.min(), g.uv_domain.min());
    EXPECT_EQ(f.uv_domain.max(), g.uv_domain.max());
    EXPECT_EQ(f.trim_loops_uv, g.trim_loops_uv);
    ASSERT_EQ(f.primitive.has_value(), g.primitive.has_value());
    if (f.primitive) {
      EXPECT_EQ(f.primitive->origin, g.primitive->origin);
      EXPECT_EQ(f.primitive->axis, g.primitive->axis);
      EXPECT_EQ(f.primitive->radius_mm, g.primitive->radius_mm);
      EXPECT_EQ(f.primitive->minor_radius_mm, g.primitive->minor_radius_mm);
      EXPECT_EQ(f.primitive->half_angle_rad, g.primitive->half_angle_rad);
    }
    ASSERT_EQ(f.occt_surface.has_value(), g.occt_surface.has_value());
    if (f.occt_surface) {
      // The same OpenCASCADE record, evaluating to the same bits.
      EXPECT_EQ(f.occt_surface->Serialize(), g.occt_surface->Serialize());
      EXPECT_EQ(f.occt_surface->type_name(), g.occt_surface->type_name());
      const Eigen::Vector2d uv = f.uv_domain.min() + Eigen::Vector2d(0.3, 0.6).cwiseProduct(f.uv_domain.sizes());
      const SurfaceDerivatives ds = f.occt_surface->Derivatives(uv.x(), uv.y()),
                               dt = g.occt_surface->Derivatives(uv.x(), uv.y());
      EXPECT_EQ(ds.p, dt.p);
      EXPECT_EQ(ds.su, dt.su);
      EXPECT_EQ(ds.suv, dt.suv);
    }
    ASSERT_EQ(f.surface.has_value(), g.surface.has_value());
    if (!f.surface) continue;
    const NurbsSurface& s = *f.surface;
    const NurbsSurface& t = *g.surface;
    EXPECT_EQ(s.degree_u(), t.degree_u());
    EXPECT_EQ(s.degree_v(), t.degree_v());
    EXPECT_EQ(s.knots_u(), t.knots_u());
    EXPECT_EQ(s.knots_v(), t.knots_v());
    EXPECT_EQ(s.control_points(), t.control_points());
    EXPECT_EQ(s.weights(), t.weights());
    // The rebuilt evaluator (homogeneous points, spans) gives the same derivatives.
    const double u = 0.3 * s.u_min() + 0.7 * s.u_max(), v = 0.6 * s.v_min() + 0.4 * s.v_max();
    const SurfaceDerivatives ds = s.Derivatives(u, v), dt = t.Derivatives(u, v);
    EXPECT_EQ(ds.p, dt.p);
    EXPECT_EQ(ds.suv, dt.suv);
  }
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.triangle_face_id, b.mesh.triangle_face_id);
  EXPECT_EQ(a.mesh.vertex_uv, b.mesh.vertex_uv);
}

void ExpectSameSummary(const CadReadSummary& a, const CadReadSummary& b) {
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.num_faces, b.num_faces);
  EXPECT_EQ(a.unsupported_faces, b.unsupported_faces);
  EXPECT_EQ(a.opencascade_faces, b.opencascade_faces);
  EXPECT_EQ(a.chord_tolerance_mm, b.chord_tolerance_mm);
  EXPECT_EQ(a.num_triangles, b.num_triangles);
  EXPECT_EQ(a.warnings, b.warnings);
}

TEST(ModelCache, IgesModelComesBackIdenticalFromTheCache) {
  const std::string cache = testing::MakeTempDir() + "/cache";
  const std::string path = testing::FixturePath("demo/demo_part.igs");
  CadReadSummary first, second;
  const CadModel read = Read(path, cache, &first);
  EXPECT_FALSE(first.from_cache);
  ASSERT_EQ(read.faces.size(), 19u);
  const CadModel cached = Read(path, cache, &second);
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(second.tessellate_seconds, 0.0);
  EXPECT_THAT(second.BriefReport(), ::testing::HasSubstr("from the model cache"));
  ExpectSameModel(read, cached);
  ExpectSameSummary(first, second);
}

// A face OpenCASCADE evaluates (no exact NURBS) is stored as OpenCASCADE's own binary record.
TEST(ModelCache, OpenCascadeEvaluatedFaceComesBackIdenticalFromTheCache) {
  const std::string cache = testing::MakeTempDir() + "/cache";
  const std::string path = testing::MakeTempDir() + "_offset.stp";
  ASSERT_TRUE(testing::WriteStep(testing::OffsetBSplineFace(2.0), path));
  CadReadSummary first, second;
  const CadModel read = Read(path, cache, &first);
  ASSERT_EQ(read.faces.size(), 1u);
  ASSERT_TRUE(read.faces[0].occt_surface.has_value());
  EXPECT_EQ(first.opencascade_faces, 1);
  const CadModel cached = Read(path, cache, &second);
  EXPECT_TRUE(second.from_cache);
  ExpectSameModel(read, cached);
  ExpectSameSummary(first, second);
}

TEST(ModelCache, MeshModelComesBackIdenticalFromTheCache) {
  const std::string cache = testing::MakeTempDir();
  const std::string path = testing::FixturePath("meshes/cube_binary.stl");
  CadReadSummary first, second;
  const CadModel read = Read(path, cache, &first);
  const CadModel cached = Read(path, cache, &second);
  EXPECT_FALSE(first.from_cache);
  EXPECT_TRUE(second.from_cache);
  ExpectSameModel(read, cached);
  ExpectSameSummary(first, second);
}

TEST(ModelCache, KeyChangesWithTheFileAndTheOptions) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/part.igs";
  fs::copy_file(testing::FixturePath("demo/demo_part.igs"), path);
  CadReadOptions options;
  uint64_t key = 0, same = 0, chord = 0, angle = 0, edited = 0;
  ASSERT_TRUE(CadCacheKey(path, options, &key, nullptr));
  ASSERT_TRUE(CadCacheKey(path, options, &same, nullptr));
  EXPECT_EQ(key, same);
  options.cache_dir = "/somewhere/else";  // where the cache is does not change what is in it
  ASSERT_TRUE(CadCacheKey(path, options, &same, nullptr));
  EXPECT_EQ(key, same);
  options.chord_tolerance_mm = 0.01;
  ASSERT_TRUE(CadCacheKey(path, options, &chord, nullptr));
  options.angular_tolerance_deg = 5.0;
  ASSERT_TRUE(CadCacheKey(path, options, &angle, nullptr));
  std::ofstream(path, std::ios::app) << " ";
  ASSERT_TRUE(CadCacheKey(path, options, &edited, nullptr));
  EXPECT_NE(key, chord);
  EXPECT_NE(chord, angle);
  EXPECT_NE(angle, edited);
  std::string error;
  EXPECT_FALSE(CadCacheKey(dir + "/missing.igs", options, &key, &error));
  EXPECT_THAT(error, ::testing::HasSubstr("missing.igs"));
}

TEST(ModelCache, OtherOptionsAreAnotherEntry) {
  const std::string cache = testing::MakeTempDir();
  const std::string path = testing::FixturePath("demo/demo_part.igs");
  CadReadSummary coarse, fine;
  const CadModel a = Read(path, cache, &coarse);
  const CadModel b = Read(path, cache, &fine, /*chord_mm=*/0.002);
  EXPECT_FALSE(fine.from_cache);
  EXPECT_GT(b.mesh.num_triangles(), a.mesh.num_triangles());
}

TEST(ModelCache, CorruptOrTruncatedEntryIsReadAgainAndRewritten) {
  const std::string cache = testing::MakeTempDir();
  const std::string path = testing::FixturePath("demo/demo_part.igs");
  CadReadSummary summary;
  const CadModel read = Read(path, cache, &summary);
  uint64_t key = 0;
  ASSERT_TRUE(CadCacheKey(path, CadReadOptions(), &key, nullptr));
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(cache)) entries.push_back(e.path());
  ASSERT_EQ(entries.size(), 1u);
  const std::string entry = entries[0].string();
  const std::string bytes = testing::ReadFile(entry);

  // One flipped byte in the payload (the checksum catches it), then a truncated file.
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;
  const std::string truncated = bytes.substr(0, bytes.size() - 100);
  for (const std::string& broken : {flipped, truncated}) {
    std::ofstream(entry, std::ios::binary | std::ios::trunc) << broken;
    CadModel model;
    CadReadSummary s;
    std::string why;
    EXPECT_FALSE(LoadCachedCadModel(cache, key, &model, &s, &why));
    EXPECT_THAT(why, ::testing::HasSubstr("truncated or corrupt"));
    const CadModel again = Read(path, cache, &s);
    EXPECT_FALSE(s.from_cache);
    ExpectSameModel(read, again);
    EXPECT_EQ(testing::ReadFile(entry), bytes);  // rewritten whole
  }
  std::ofstream(entry, std::ios::binary | std::ios::trunc) << "not a cache entry";
  CadModel model;
  std::string why;
  EXPECT_FALSE(LoadCachedCadModel(cache, key, &model, &summary, &why));
  EXPECT_THAT(why, ::testing::HasSubstr("not a cadinspect model cache entry"));
}

TEST(ModelCache, UnwritableCacheStillReadsTheModel) {
  const std::string dir = testing::MakeTempDir();
  std::ofstream(dir + "/file") << "a file, not a directory";
  CadReadSummary summary;
  const CadModel model = Read(testing::FixturePath("demo/demo_part.igs"), dir + "/file/cache", &summary);
  EXPECT_EQ(model.faces.size(), 19u);
  EXPECT_FALSE(summary.from_cache);
}

std::string EntryName(uint64_t key) {
  char name[32];
  std::snprintf(name, sizeof(name), "%016llx.cadmodel", static_cast<unsigned long long>(key));
  return name;
}

TEST(ModelCache, KeepsTheMostRecentlyUsedEntries) {
  const std::string cache = testing::MakeTempDir();
  const CadModel model;
  CadReadSummary summary;
  summary.termination = CadReadTermination::kSuccess;
  const auto now = fs::file_time_type::clock::now();
  for (uint64_t k = 0; k <= kMaxCachedModels; ++k) {
    ASSERT_TRUE(SaveCachedCadModel(cache, 1000 + k, model, summary).ok());
    // Entry k was last used k minutes after entry 0, the least recently used.
    fs::last_write_time(cache + "/" + EntryName(1000 + k), now - std::chrono::minutes(100 - k));
  }
  EXPECT_FALSE(fs::exists(cache + "/" + EntryName(1000)));
  for (uint64_t k = 1; k <= kMaxCachedModels; ++k) EXPECT_TRUE(fs::exists(cache + "/" + EntryName(1000 + k)));
  // Loading entry 1001 makes it the most recently used: the next entry pushes 1002 out.
  CadModel loaded;
  CadReadSummary loaded_summary;
  ASSERT_TRUE(LoadCachedCadModel(cache, 1001, &loaded, &loaded_summary));
  ASSERT_TRUE(SaveCachedCadModel(cache, 2000, model, summary).ok());
  EXPECT_TRUE(fs::exists(cache + "/" + EntryName(1001)));
  EXPECT_FALSE(fs::exists(cache + "/" + EntryName(1002)));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(cache)) entries += e.path().extension() == ".cadmodel";
  EXPECT_EQ(entries, kMaxCachedModels);
}

TEST(ModelCache, DirectoryFromTheEnvironment) {
  setenv("CADINSPECT_CACHE_DIR", "off", 1);
  EXPECT_EQ(DefaultCadCacheDirectory(), "");
  setenv("CADINSPECT_CACHE_DIR", "/tmp/models", 1);
  EXPECT_EQ(DefaultCadCacheDirectory(), "/tmp/models");
  unsetenv("CADINSPECT_CACHE_DIR");
  setenv("XDG_CACHE_HOME", "/tmp/xdg", 1);
  EXPECT_EQ(DefaultCadCacheDirectory(), "/tmp/xdg/cadinspect");
  unsetenv("XDG_CACHE_HOME");
  setenv("HOME", "/home/qa", 1);
  EXPECT_EQ(DefaultCadCacheDirectory(), "/home/qa/.cache/cadinspect");
}

}  // namespace
}  // namespace cadinspect
