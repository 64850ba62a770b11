#include "cad/mesh_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

Mesh Read(const std::string& path, MeshReadInfo* info = nullptr, LengthUnit units = LengthUnit::kMillimetre) {
  Mesh mesh;
  MeshReadOptions options;
  options.units = units;
  const Status s = ReadMesh(path, options, &mesh, info);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return mesh;
}

Status ReadError(const std::string& path) {
  Mesh mesh;
  const Status s = ReadMesh(path, MeshReadOptions(), &mesh, nullptr);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << s.ToString();
  EXPECT_THAT(s.message(), HasSubstr(path));  // every message names the file
  EXPECT_TRUE(mesh.triangles.empty());
  return s;
}

// Signed volume by the divergence theorem: positive only when every triangle winds
// counter-clockwise seen from outside.
double SignedVolume(const Mesh& m) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  }
  return v / 6.0;  // one division: integer triple products stay exact
}

// Random indexed mesh whose coordinates are float32-exact (binary STL stores float32).
Mesh RandomMesh(Rng& rng) {
  Mesh mesh;
  for (int i = 0; i < 60; ++i) {
    mesh.vertices.emplace_back(static_cast<float>(rng.Normal(0, 50)), static_cast<float>(rng.Normal(0, 50)),
                               static_cast<float>(rng.Uniform(-1, 1)));
  }
  for (int t = 0; t < 100; ++t) {
    // Distinct indices; every vertex used so that welding keeps them all.
    const int a = t % 60, b = (t * 7 + 1) % 60, c = (t * 13 + 2) % 60;
    if (a == b || b == c || a == c) continue;
    mesh.triangles.emplace_back(a, b, c);
    mesh.triangle_face_id.push_back(1 + t % 5);
  }
  return mesh;
}

TEST(MeshReadOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(MeshReadOptions().Check(&error)) << error;
}

TEST(MeshFormat, StringsRoundTrip) {
  for (MeshFormat f : {MeshFormat::kStlBinary, MeshFormat::kStlAscii, MeshFormat::kPlyBinary, MeshFormat::kPlyAscii,
                       MeshFormat::kObj}) {
    MeshFormat back;
    ASSERT_TRUE(FromString(ToString(f), &back));
    EXPECT_EQ(back, f);
  }
}

TEST(MeshIoFixtures, TheCubeReadsTheSameFromEveryFormat) {
  const struct {
    const char* file;
    const char* format;
  } cases[] = {{"meshes/cube_binary.stl", "stl-binary"}, {"meshes/cube_ascii.stl", "stl-ascii"},
               {"meshes/cube_ascii_crlf.stl", "stl-ascii"}, {"meshes/cube_faces_ascii.ply", "ply-ascii"},
               {"meshes/cube_quads.obj", "obj"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    MeshReadInfo info;
    const Mesh mesh = Read(testing::FixturePath(c.file), &info);
    EXPECT_EQ(info.format, c.format);
    EXPECT_EQ(mesh.num_triangles(), 12u);
    EXPECT_EQ(mesh.vertices.size(), 8u);  // STL soup welded to the 8 corners
    EXPECT_EQ(info.degenerate_triangles, 0u);
    EXPECT_THAT(mesh.BoundingBox().min(), EigenNear(Eigen::Vector3d(0, 0, 0), 0.0));
    EXPECT_THAT(mesh.BoundingBox().max(), EigenNear(Eigen::Vector3d(20, 20, 20), 0.0));
    // 20^3 with outward winding; exact: all products of small integers.
    EXPECT_EQ(SignedVolume(mesh), 8000.0);
  }
}

TEST(MeshIoFixtures, BinaryStlWhoseHeaderBeginsWithSolid) {
  const std::string path = testing::FixturePath("meshes/cube_binary.stl");
  EXPECT_EQ(testing::ReadFile(path).substr(0, 5), "solid");
  MeshReadInfo info;
  Read(path, &info);
  EXPECT_EQ(info.format, "stl-binary");
}

TEST(MeshIoFixtures, PlyFaceIdsReachEveryTriangleOfTheirPolygon) {
  const Mesh mesh = Read(testing::FixturePath("meshes/cube_faces_ascii.ply"));
  ASSERT_EQ(mesh.triangle_face_id.size(), 12u);
  for (size_t t = 0; t < 12; ++t) EXPECT_EQ(mesh.triangle_face_id[t], static_cast<int>(t / 2) + 1);
}

TEST(MeshIoRealData, OcctAsciiStl) {
  const std::string path = testing::SharedPath("realdata/occt-shape-stl-ascii/shape_ascii.stl");
  if (path.empty()) GTEST_SKIP() << "shared real data not present";
  MeshReadInfo info;
  const Mesh mesh = Read(path, &info);
  EXPECT_EQ(mesh.num_triangles(), 494u);  // SOURCE.txt: 494 facets
  // SOURCE.txt bbox x -87..210, z -158..-68 (rounded to the mm there).
  EXPECT_NEAR(mesh.BoundingBox().min().x(), -87.0, 0.5);
  EXPECT_NEAR(mesh.BoundingBox().max().x(), 210.0, 0.5);
  EXPECT_NEAR(mesh.BoundingBox().min().z(), -158.0, 0.6);
  EXPECT_NEAR(mesh.BoundingBox().max().z(), -68.0, 0.6);
}

TEST(MeshIo, EveryFormatRoundTrips) {
  const std::string dir = testing::MakeTempDir();
  const Mesh mesh = RandomMesh(testing::TestRng());
  for (MeshFormat f : {MeshFormat::kStlBinary, MeshFormat::kStlAscii, MeshFormat::kPlyBinary, MeshFormat::kPlyAscii,
                       MeshFormat::kObj}) {
    SCOPED_TRACE(ToString(f));
    const std::string ext = f == MeshFormat::kObj ? ".obj" : (f == MeshFormat::kPlyBinary || f == MeshFormat::kPlyAscii) ? ".ply" : ".stl";
    const std::string path = dir + "/m_" + ToString(f) + ext;
    ASSERT_TRUE(WriteMesh(path, mesh, f).ok());
    const Mesh back = Read(path);
    ASSERT_EQ(back.num_triangles(), mesh.num_triangles());
    const bool indexed = f != MeshFormat::kStlBinary && f != MeshFormat::kStlAscii;
    if (indexed) {
      EXPECT_EQ(back.vertices, mesh.vertices);
      EXPECT_EQ(back.triangles, mesh.triangles);
    }
    // STL is triangle soup: compare each triangle's corners, exactly (float32-exact data).
    for (size_t t = 0; t < mesh.num_triangles(); ++t) {
      for (int k = 0; k < 3; ++k) ASSERT_EQ(back.vertices[back.triangles[t][k]], mesh.vertices[mesh.triangles[t][k]]);
    }
    if (f == MeshFormat::kPlyBinary || f == MeshFormat::kPlyAscii) EXPECT_EQ(back.triangle_face_id, mesh.triangle_face_id);
  }
}

TEST(MeshIo, UnitsScaleVertices) {
  const Mesh inch = Read(testing::FixturePath("meshes/cube_binary.stl"), nullptr, LengthUnit::kInch);
  EXPECT_EQ(inch.BoundingBox().max(), Eigen::Vector3d(20 * 25.4, 20 * 25.4, 20 * 25.4));
}

TEST(MeshIoBadInput, EmptyMissingAndDirectory) {
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/empty.stl", "");
  EXPECT_THAT(ReadError(dir + "/empty.stl").message(), HasSubstr("empty file"));
  EXPECT_THAT(ReadError(dir + "/missing.obj").message(), HasSubstr("cannot open"));
  std::filesystem::create_directory(dir + "/folder.stl");
  EXPECT_THAT(ReadError(dir + "/folder.stl").message(), HasSubstr("is a directory"));
}

TEST(MeshIoBadInput, TruncatedBinaryStlWithSolidHeader) {
  const std::string dir = testing::MakeTempDir();
  const std::string cube = testing::ReadFile(testing::FixturePath("meshes/cube_binary.stl"));
  WriteBytes(dir + "/cut.stl", cube.substr(0, 84 + 50 * 5 + 17));
  EXPECT_THAT(ReadError(dir + "/cut.stl").message(),
              HasSubstr("byte 80: binary STL header promises 12 triangles (684 bytes) but the file has 351 bytes (truncated)"));
  WriteBytes(dir + "/tiny.stl", "\x01\x02\x03");
  EXPECT_THAT(ReadError(dir + "/tiny.stl").message(), HasSubstr("too short for a binary STL"));
}

TEST(MeshIoBadInput, AsciiStlErrorsNameTheLine) {
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/nan.stl", "solid s\r\nfacet normal 0 0 1\r\nouter loop\r\nvertex 0 0 0\r\nvertex 1 0 zero\r\n");
  EXPECT_THAT(ReadError(dir + "/nan.stl").message(),
              HasSubstr("nan.stl: line 5: vertex coordinate: expected a number, found 'zero'"));
  WriteBytes(dir + "/two.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n");
  EXPECT_THAT(ReadError(dir + "/two.stl").message(), HasSubstr("line 2: facet with 2 vertices"));
  WriteBytes(dir + "/cut.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n");
  EXPECT_THAT(ReadError(dir + "/cut.stl").message(), HasSubstr("expected 'vertex' or 'endloop', found end of file"));
}

TEST(MeshIoBadInput, PlyCountsIndicesAndMissingFaces) {
  const std::string dir = testing::MakeTempDir();
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  WriteBytes(dir + "/huge.ply", head + "element face 1000000000000\nproperty list uchar int vertex_indices\nend_header\n"
                                       "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(ReadError(dir + "/huge.ply").message(), HasSubstr("line 7: element 'face' declares 1000000000000 items"));
  WriteBytes(dir + "/index.ply", head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_THAT(ReadError(dir + "/index.ply").message(),
              HasSubstr("line 13: element 'face' item 0, property 'vertex_indices': vertex index 7"));
  WriteBytes(dir + "/cloud.ply", head + "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_THAT(ReadError(dir + "/cloud.ply").message(), HasSubstr("no faces"));
}

// A vertex count edited to 0 with faces after it: refused at the count, before any face index
// is decoded (a sanitizer finding: the decoder was pointed at the empty vertex array).
TEST(MeshIoBadInput, PlyWithoutVerticesIsRefused) {
  const std::string dir = testing::MakeTempDir();
  std::string cube = testing::ReadFile(testing::FixturePath("meshes/cube_faces_ascii.ply"));
  cube.replace(cube.find("element vertex 8"), 16, "element vertex 0");
  WriteBytes(dir + "/empty.ply", cube);
  EXPECT_THAT(ReadError(dir + "/empty.ply").message(), HasSubstr("empty.ply: line 4: element 'vertex' is empty"));
}

// A face count edited down (or data appended) leaves faces the header does not declare: refused,
// not read as a smaller mesh.
TEST(MeshIoBadInput, PlyDataBeyondItsCountsIsRefused) {
  const std::string dir = testing::MakeTempDir();
  const std::string cube = testing::ReadFile(testing::FixturePath("meshes/cube_faces_ascii.ply"));
  std::string five = cube;
  five.replace(five.find("element face 6"), 14, "element face 5");
  WriteBytes(dir + "/five.ply", five);
  EXPECT_THAT(ReadError(dir + "/five.ply").message(), HasSubstr("five.ply: line 25: 12 bytes of data follow element 'face'"));
  WriteBytes(dir + "/more.ply", cube + "4 0 1 2 3 7\n");
  EXPECT_THAT(ReadError(dir + "/more.ply").message(), HasSubstr("more.ply: line 26: 12 bytes of data follow"));
}

// An ascii list count far beyond the text left (a fuzzing finding: 166 666 666 vertex indices
// sized a 1.3 GB list before the first value was missed) is refused at the count.
TEST(MeshIoBadInput, PlyAsciiListLongerThanTheFileIsRefused) {
  const std::string dir = testing::MakeTempDir();
  std::string cube = testing::ReadFile(testing::FixturePath("meshes/cube_faces_ascii.ply"));
  cube.replace(cube.find("4 0 3 2 1 1"), 11, "166666666 0 3 2 1 1");
  WriteBytes(dir + "/long.ply", cube);
  EXPECT_THAT(ReadError(dir + "/long.ply").message(),
              HasSubstr("long.ply: line 20: element 'face' item 0, property 'vertex_indices': truncated list of "
                        "166666666 values (71 bytes left)"));
}

// A face id names a CAD face (1-based int): a huge, fractional or zero id is refused, never
// converted to an int it does not fit.
TEST(MeshIoBadInput, PlyFaceIdsThatAreNotPositiveIntegersAreRefused) {
  const std::string dir = testing::MakeTempDir();
  const std::string cube = testing::ReadFile(testing::FixturePath("meshes/cube_faces_ascii.ply"));
  for (const char* id : {"5.6e47", "2.5", "0", "nan"}) {
    std::string bad = cube;
    bad.replace(bad.find("4 0 3 2 1 1"), 11, std::string("4 0 3 2 1 ") + id);
    WriteBytes(dir + "/id.ply", bad);
    const std::string message = ReadError(dir + "/id.ply").message();
    EXPECT_THAT(message, HasSubstr("id.ply: line ")) << id;
    EXPECT_THAT(message, HasSubstr(": face row 1 has face_id ")) << id;
    EXPECT_THAT(message, HasSubstr(", not a positive integer")) << id;
  }
}

// An element without properties takes no bytes: its count, however large, costs nothing.
TEST(MeshIoBadInput, PlyElementWithoutPropertiesIsSkipped) {
  const std::string dir = testing::MakeTempDir();
  std::string cube = testing::ReadFile(testing::FixturePath("meshes/cube_faces_ascii.ply"));
  cube.insert(cube.find("element vertex"), "element empty 44570718311\n");
  WriteBytes(dir + "/empty.ply", cube);
  MeshReadInfo info;
  EXPECT_EQ(Read(dir + "/empty.ply", &info).num_triangles(), 12u);
}

// An ascii STL cut between two facets reads, with a warning the CAD reader passes on.
TEST(MeshIoBadInput, AsciiStlWithoutEndsolidWarns) {
  const std::string cube = testing::ReadFile(testing::FixturePath("meshes/cube_ascii.stl"));
  const std::string path = testing::MakeTempDir() + "/cut.stl";
  WriteBytes(path, cube.substr(0, cube.rfind("endsolid")));
  MeshReadInfo info;
  const Mesh mesh = Read(path, &info);
  EXPECT_EQ(mesh.num_triangles(), 12u);
  ASSERT_EQ(info.warnings.size(), 1u);
  EXPECT_THAT(info.warnings[0], HasSubstr("ends without 'endsolid' after 12 facets: it may be truncated"));
}

TEST(MeshIoBadInput, ObjIndicesAndNaNVertices) {
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  EXPECT_THAT(ReadError(dir + "/range.obj").message(), HasSubstr("range.obj: line 4: face vertex index 4 out of range"));
  WriteBytes(dir + "/word.obj", "v 0 0 0\nv 1 x 0\n");
  EXPECT_THAT(ReadError(dir + "/word.obj").message(), HasSubstr("line 2: vertex coordinate 2: expected a number, found 'x'"));
  // A NaN vertex removes its two triangles; the other two remain, renumbered.
  WriteBytes(dir + "/nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nv 0 0 1\n"
                               "f 1 2 3\nf 1 2 4\nf 4 3 1\nf 1 3 5\n");
  MeshReadInfo info;
  const Mesh mesh = Read(dir + "/nan.obj", &info);
  EXPECT_EQ(info.dropped_non_finite, 2u);
  ASSERT_EQ(mesh.num_triangles(), 2u);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
}

TEST(MeshIoBadInput, ContentThatIsNotTheClaimedFormat) {
  const std::string dir = testing::MakeTempDir();
  WriteBytes(dir + "/points.stl", "1 2 3\n4 5 6\n7 8 9\n");
  EXPECT_THAT(ReadError(dir + "/points.stl").message(), HasSubstr("not ascii STL"));
  WriteBytes(dir + "/stl.ply", testing::ReadFile(testing::FixturePath("meshes/cube_binary.stl")));
  EXPECT_THAT(ReadError(dir + "/stl.ply").message(), HasSubstr("byte 0: not a PLY file"));
  WriteBytes(dir + "/stl.obj", testing::ReadFile(testing::FixturePath("meshes/cube_binary.stl")));
  EXPECT_THAT(ReadError(dir + "/stl.obj").message(), HasSubstr("binary data in a text OBJ file"));
}

TEST(MeshIoWrite, BadMeshesAndPathsLeaveNoFile) {
  const std::string dir = testing::MakeTempDir();
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}};
  mesh.triangles = {{0, 1, 2}};
  const Status s = WriteMesh(dir + "/bad.stl", mesh, MeshFormat::kStlBinary);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("triangle 0"));
  mesh.vertices.emplace_back(0, 1, 0);
  EXPECT_EQ(WriteMesh(dir + "/none/x.stl", mesh, MeshFormat::kStlBinary).code(), StatusCode::kInvalidInput);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  // The binary STL we write never begins with "solid".
  ASSERT_TRUE(WriteMesh(dir + "/ok.stl", mesh, MeshFormat::kStlBinary).ok());
  EXPECT_NE(testing::ReadFile(dir + "/ok.stl").substr(0, 5), "solid");
  EXPECT_EQ(std::filesystem::file_size(dir + "/ok.stl"), 84u + 50u);
}

}  // namespace
}  // namespace cadinspect
