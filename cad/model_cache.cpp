#include "cad/model_cache.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <type_traits>
#include <vector>

#include "common/atomic_file.h"
#include "common/byte_codec.h"
#include "common/file_read.h"
#include "common/logging.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'C', 'A', 'D', 'I', 'M', 'D', 'L', '\n'};
constexpr uint32_t kFormatVersion = 2;  // bump when the layout below or the reader's output changes
constexpr const char* kExtension = ".cadmodel";

// 64-bit hash over 8-byte words (multiply-xor, splitmix64 finaliser): a cache key, not a
// cryptographic digest.
uint64_t Mix(uint64_t h) {
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}

uint64_t Hash(const void* data, size_t size, uint64_t seed) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  uint64_t h = Mix(seed ^ (size * 0x9e3779b97f4a7c15ULL));
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    uint64_t word;
    std::memcpy(&word, bytes + i, 8);
    h = (h ^ Mix(word)) * 0x9e3779b97f4a7c15ULL;
  }
  uint64_t tail = 0;
  std::memcpy(&tail, bytes + i, size - i);
  return Mix(h ^ Mix(tail ^ 0x1234567ULL));
}

template <typename T>
uint64_t HashValue(const T& value, uint64_t seed) {
  static_assert(std::is_trivially_copyable_v<T>);  // no padding bytes in what is hashed here
  return Hash(&value, sizeof(T), seed);
}

uint64_t HashText(const std::string& text, uint64_t seed) { return Hash(text.data(), text.size(), seed); }

void PutFace(const Face& f, ByteWriter* w) {
  w->Put(f.id);
  w->Put(f.source_id);
  w->PutText(f.name);
  w->Put(static_cast<int32_t>(f.type));
  w->Put(f.area_mm2);
  w->Put(Eigen::Vector3d(f.bbox.min()));
  w->Put(Eigen::Vector3d(f.bbox.max()));
  w->Put<uint8_t>(f.reversed);
  w->Put<uint8_t>(f.surface.has_value());
  if (f.surface) {
    const NurbsSurface& s = *f.surface;
    for (int n : {s.degree_u(), s.degree_v(), s.num_u(), s.num_v()}) w->Put<int32_t>(n);
    w->PutArray(s.knots_u());
    w->PutArray(s.knots_v());
    w->PutArray(s.control_points());
    w->PutArray(s.weights());
  }
  // OpenCASCADE's own binary record of the surface: read back, it evaluates bit for bit alike.
  w->Put<uint8_t>(f.occt_surface.has_value());
  if (f.occt_surface) w->PutText(f.occt_surface->Serialize());
  w->PutText(f.unsupported_reason);
  w->Put(Eigen::Vector2d(f.uv_domain.min()));
  w->Put(Eigen::Vector2d(f.uv_domain.max()));
  w->Put<uint64_t>(f.trim_loops_uv.size());
  for (const auto& loop : f.trim_loops_uv) w->PutArray(loop);
  w->Put<uint8_t>(f.primitive.has_value());
  if (f.primitive) {
    const Primitive& p = *f.primitive;
    w->Put(p.origin);
    w->Put(p.axis);
    for (double x : {p.radius_mm, p.minor_radius_mm, p.half_angle_rad}) w->Put(x);
  }
}

bool GetFace(ByteReader* r, Face* f) {
  f->id = r->Get<int>();
  f->source_id = r->Get<int>();
  f->name = r->GetText();
  const auto type = r->Get<int32_t>();
  if (type < 0 || type > static_cast<int32_t>(SurfaceType::kOther)) return false;
  f->type = static_cast<SurfaceType>(type);
  f->area_mm2 = r->Get<double>();
  const auto box_min = r->Get<Eigen::Vector3d>();
  const auto box_max = r->Get<Eigen::Vector3d>();
  f->bbox = Eigen::AlignedBox3d(box_min, box_max);
  f->reversed = r->Get<uint8_t>() != 0;
  if (r->Get<uint8_t>() != 0) {
    const int degree_u = r->Get<int32_t>(), degree_v = r->Get<int32_t>();
    const int num_u = r->Get<int32_t>(), num_v = r->Get<int32_t>();
    auto knots_u = r->GetArray<double>();
    auto knots_v = r->GetArray<double>();
    auto points = r->GetArray<Eigen::Vector3d>();
    auto weights = r->GetArray<double>();
    if (!r->ok()) return false;
    f->surface.emplace(degree_u, degree_v, std::move(knots_u), std::move(knots_v), num_u, num_v,
                       std::move(points), std::move(weights));
    if (!f->surface->Check(nullptr)) return false;
  }
  if (r->Get<uint8_t>() != 0) {
    const std::string bytes = r->GetText();
    if (!r->ok()) return false;
    f->occt_surface = OcctSurface::Deserialize(bytes, nullptr);
    if (!f->occt_surface) return false;
  }
  f->unsupported_reason = r->GetText();
  const auto uv_min = r->Get<Eigen::Vector2d>();
  const auto uv_max = r->Get<Eigen::Vector2d>();
  f->uv_domain = Eigen::AlignedBox2d(uv_min, uv_max);
  const auto loops = r->Get<uint64_t>();
  for (uint64_t k = 0; k < loops && r->ok(); ++k) f->trim_loops_uv.push_back(r->GetArray<Eigen::Vector2d>());
  if (r->Get<uint8_t>() != 0) {
    Primitive& p = f->primitive.emplace();
    p.origin = r->Get<Eigen::Vector3d>();
    p.axis = r->Get<Eigen::Vector3d>();
    p.radius_mm = r->Get<double>();
    p.minor_radius_mm = r->Get<double>();
    p.half_angle_rad = r->Get<double>();
  }
  return r->ok();
}

std::string EntryPath(const std::string& dir, uint64_t key) {
  char name[32];
  std::snprintf(name, sizeof(name), "%016llx", static_cast<unsigned long long>(key));
  return (fs::path(dir) / (std::string(name) + kExtension)).string();
}

// Removes the least recently used entries beyond kMaxCachedModels or kMaxCacheBytes (loading
// touches an entry); the most recent entry always stays.
void Prune(const std::string& dir) {
  std::error_code ec;
  struct Entry {
    fs::file_time_type used;
    uintmax_t bytes;
    fs::path path;
  };
  std::vector<Entry> entries;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == kExtension) entries.push_back({e.last_write_time(ec), e.file_size(ec), e.path()});
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used > b.used; });
  uintmax_t total = 0;
  for (size_t i = 0; i < entries.size(); ++i) {
    total += entries[i].bytes;
    if (i > 0 && (i >= static_cast<size_t>(kMaxCachedModels) || total > kMaxCacheBytes)) fs::remove(entries[i].path, ec);
  }
}

}  // namespace

std::string DefaultCadCacheDirectory() {
  if (const char* dir = std::getenv("CADINSPECT_CACHE_DIR"); dir && *dir)
    return std::string(dir) == "off" ? std::string() : std::string(dir);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return (fs::path(xdg) / "cadinspect").string();
  if (const char* home = std::getenv("HOME"); home && *home) return (fs::path(home) / ".cache" / "cadinspect").string();
  return {};
}

bool CadCacheKey(const std::string& path, const CadReadOptions& options, uint64_t* key, std::string* error) {
  std::string bytes;
  if (Status s = ReadFileBytes(path, &bytes); !s.ok()) {
    if (error) *error = s.message();
    return false;
  }
  uint64_t h = Hash(bytes.data(), bytes.size(), kFormatVersion);
  h = HashValue(options.chord_tolerance_mm, h);
  h = HashValue(options.angular_tolerance_deg, h);
  h = HashValue(options.mesh_units, h);
  h = HashValue(options.feature_angle_deg, h);
  // The executable: a rebuilt reader may make another model from the same file.
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  h = HashText(self.string(), h);
  h = HashValue(static_cast<uint64_t>(fs::file_size(self, ec)), h);
  h = HashValue(fs::last_write_time(self, ec).time_since_epoch().count(), h);
  *key = h;
  return true;
}

std::string EncodeCadModel(const CadModel& model, const CadReadSummary& summary) {
  ByteWriter w;
  w.Put<int32_t>(static_cast<int32_t>(summary.termination));
  w.PutText(summary.message);
  w.PutText(summary.format);
  w.Put(summary.num_faces);
  w.Put(summary.unsupported_faces);
  w.Put(summary.opencascade_faces);
  w.Put(summary.chord_tolerance_mm);
  w.Put<uint64_t>(summary.num_triangles);
  w.Put<uint64_t>(summary.warnings.size());
  for (const std::string& text : summary.warnings) w.PutText(text);
  w.PutText(model.format);
  w.Put(model.chord_tolerance_mm);
  w.Put<uint64_t>(model.faces.size());
  for (const Face& f : model.faces) PutFace(f, &w);
  w.PutArray(model.mesh.vertices);
  w.PutArray(model.mesh.triangles);
  w.PutArray(model.mesh.triangle_face_id);
  w.PutArray(model.mesh.vertex_uv);
  return std::move(w.mutable_bytes());
}

bool DecodeCadModel(std::string_view bytes, CadModel* model, CadReadSummary* summary, std::string* why) {
  auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  ByteReader r(bytes);
  CadModel m;
  CadReadSummary s;
  const auto termination = r.Get<int32_t>();
  if (termination != static_cast<int32_t>(CadReadTermination::kSuccess) &&
      termination != static_cast<int32_t>(CadReadTermination::kPartial))
    return fail("not a usable model");
  s.termination = static_cast<CadReadTermination>(termination);
  s.message = r.GetText();
  s.format = r.GetText();
  s.num_faces = r.Get<int>();
  s.unsupported_faces = r.Get<int>();
  s.opencascade_faces = r.Get<int>();
  s.chord_tolerance_mm = r.Get<double>();
  s.num_triangles = r.Get<uint64_t>();
  const auto warnings = r.Get<uint64_t>();
  for (uint64_t k = 0; k < warnings && r.ok(); ++k) s.warnings.push_back(r.GetText());
  m.format = r.GetText();
  m.chord_tolerance_mm = r.Get<double>();
  const auto faces = r.Get<uint64_t>();
  if (!r.ok() || faces > bytes.size()) return fail("corrupt face list");
  m.faces.resize(faces);
  for (Face& f : m.faces)
    if (!GetFace(&r, &f)) return fail("corrupt face");
  m.mesh.vertices = r.GetArray<Eigen::Vector3d>();
  m.mesh.triangles = r.GetArray<Eigen::Vector3i>();
  m.mesh.triangle_face_id = r.GetArray<int>();
  m.mesh.vertex_uv = r.GetArray<Eigen::Vector2d>();
  if (!r.ok() || !r.at_end() || static_cast<int>(m.faces.size()) != s.num_faces) return fail("corrupt mesh");
  // Every index in range: a model from a damaged entry or child must not send a caller out of bounds.
  const Mesh& mesh = m.mesh;
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  if ((!mesh.triangle_face_id.empty() && mesh.triangle_face_id.size() != mesh.triangles.size()) ||
      (!mesh.vertex_uv.empty() && mesh.vertex_uv.size() != mesh.vertices.size()) || mesh.vertices.size() > INT32_MAX) {
    return fail("corrupt mesh arrays");
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const int face = mesh.triangle_face_id.empty() ? 0 : mesh.triangle_face_id[t];
    if (tri.minCoeff() < 0 || tri.maxCoeff() >= num_vertices || face < 0 || face > s.num_faces) {
      return fail("corrupt mesh indices");
    }
  }
  for (size_t k = 0; k < m.faces.size(); ++k) {
    if (m.faces[k].id != static_cast<int>(k) + 1) return fail("corrupt face ids");
  }
  *model = std::move(m);
  *summary = std::move(s);
  return true;
}

bool LoadCachedCadModel(const std::string& dir, uint64_t key, CadModel* model, CadReadSummary* summary,
                        std::string* why) {
  const std::string path = EntryPath(dir, key);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  auto fail = [&](const std::string& reason) {
    if (why) *why = path + ": " + reason;
    return false;
  };
  std::string bytes;
  if (!ReadFileBytes(path, &bytes).ok()) return fail("cannot be read");
  constexpr size_t kHeader = sizeof(kMagic) + sizeof(uint32_t) + 3 * sizeof(uint64_t);
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    return fail("not a cadinspect model cache entry");
  ByteReader header(std::string_view(bytes).substr(sizeof(kMagic), kHeader - sizeof(kMagic)));
  const auto version = header.Get<uint32_t>();
  const auto stored_key = header.Get<uint64_t>();
  const auto size = header.Get<uint64_t>();
  const auto checksum = header.Get<uint64_t>();
  const std::string_view payload = std::string_view(bytes).substr(kHeader);
  if (version != kFormatVersion || stored_key != key) return fail("made by another format or for another key");
  if (payload.size() != size || Hash(payload.data(), payload.size(), key) != checksum)
    return fail("truncated or corrupt");
  std::string reason;
  if (!DecodeCadModel(payload, model, summary, &reason)) return fail(reason);
  fs::last_write_time(path, fs::file_time_type::clock::now(), ec);  // most recently used
  return true;
}

Status SaveCachedCadModel(const std::string& dir, uint64_t key, const CadModel& model,
                          const CadReadSummary& summary) {
  const std::string payload = EncodeCadModel(model, summary);
  ByteWriter header;
  header.Put(kFormatVersion);
  header.Put(key);
  header.Put<uint64_t>(payload.size());
  header.Put(Hash(payload.data(), payload.size(), key));
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::InvalidInput(dir + ": cannot create the model cache directory: " + ec.message());
  const std::string path = EntryPath(dir, key);
  AtomicFile file(path, /*binary=*/true);
  if (!file.is_open()) return Status::InvalidInput(path + ": cannot create the model cache entry");
  file.stream().write(kMagic, sizeof(kMagic));
  file.stream() << header.bytes() << payload;
  if (Status s = file.Commit(); !s.ok()) return s;
  Prune(dir);
  return Status::Ok();
}

}  // namespace cadinspect
