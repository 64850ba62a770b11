#include "common/ply_format.h"

#include <vector>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

using ::testing::HasSubstr;

TEST(PlyHeader, ParsesElementsPropertiesAndInfo) {
  const std::string file =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment hello world\r\nobj_info num_rows 2\r\n"
      "element vertex 2\r\nproperty float x\r\nproperty float64 y\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\nend_header\r\n" +
      std::string(2 * 12 + 1 + 3 * 4, '\0');
  PlyHeader header;
  ASSERT_TRUE(ParsePlyHeader("a.ply", file, &header).ok());
  EXPECT_EQ(header.encoding, PlyEncoding::kBinaryBigEndian);
  ASSERT_EQ(header.elements.size(), 2u);
  EXPECT_EQ(header.elements[0].count, 2u);
  EXPECT_EQ(header.elements[0].FixedStride(), 12u);
  EXPECT_EQ(header.elements[0].PropertyOffset(1), 4u);
  EXPECT_EQ(header.elements[1].FixedStride(), 0u);
  EXPECT_TRUE(header.elements[1].properties[0].is_list);
  EXPECT_EQ(header.comments[0], "hello world");
  EXPECT_EQ(header.InfoInteger("num_rows"), 2);
  EXPECT_EQ(header.InfoInteger("num_cols"), -1);
  EXPECT_EQ(header.data_offset, file.size() - 37);
}

TEST(PlyHeader, FormatThenParseRoundTrips) {
  PlyHeader header;
  header.encoding = PlyEncoding::kAscii;
  header.comments = {"c"};
  header.elements.push_back({"vertex", 1, {{"x", ScalarType::kFloat64, false, ScalarType::kUint8}}, 0});
  header.elements.push_back({"face", 1, {{"vertex_indices", ScalarType::kInt32, true, ScalarType::kUint8}}, 0});
  const std::string file = FormatPlyHeader(header) + "1.5\n3 0 0 0\n";
  PlyHeader back;
  ASSERT_TRUE(ParsePlyHeader("b.ply", file, &back).ok());
  EXPECT_EQ(back.encoding, PlyEncoding::kAscii);
  ASSERT_EQ(back.elements.size(), 2u);
  EXPECT_EQ(back.elements[1].properties[0].type, ScalarType::kInt32);
  EXPECT_EQ(back.elements[1].properties[0].count_type, ScalarType::kUint8);
}

TEST(PlyHeader, RejectsMalformedHeadersNamingTheLine) {
  struct Case {
    std::string file;
    std::string message;
  };
  const Case cases[] = {
      {"solid x\n", "c.ply: byte 0: not a PLY file"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no 'end_header'"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "c.ply: line 3: property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n1\n", "c.ply: line 4: malformed property"},
      {"ply\nformat utf8 1.0\nend_header\n", "c.ply: line 2: unknown PLY format"},
      {"ply\nformat ascii 1.0\nfrobnicate\nend_header\n", "c.ply: line 3: unknown PLY header keyword"},
      {"ply\nelement vertex 0\nend_header\n", "no 'format' line"},
      {"ply\nformat ascii 1.0\nelement vertex lots\nend_header\n", "c.ply: line 3: malformed element"},
  };
  for (const Case& c : cases) {
    PlyHeader header;
    const Status s = ParsePlyHeader("c.ply", c.file, &header);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << c.file;
    EXPECT_THAT(s.message(), HasSubstr(c.message)) << c.file;
  }
}

TEST(PlyHeader, CountsBeyondTheFileFailBeforeAllocation) {
  // 10^12 vertices of 12 bytes and a count whose byte size overflows 64 bits.
  for (const std::string count : {"1000000000000", "18446744073709551615"}) {
    const std::string file = "ply\nformat binary_little_endian 1.0\nelement vertex " + count +
                             "\nproperty float x\nproperty float y\nproperty float z\nend_header\n" +
                             std::string(120, '\0');
    PlyHeader header;
    const Status s = ParsePlyHeader("big.ply", file, &header);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
    EXPECT_THAT(s.message(), HasSubstr("big.ply: line 3: element 'vertex' declares " + count));
  }
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nend_header\n1\n";
  PlyHeader header;
  EXPECT_THAT(ParsePlyHeader("a.ply", ascii, &header).message(), HasSubstr("only 2 bytes follow the header"));
}

TEST(PlyBodyReader, ReadsBinaryListsAndScalarsBigEndian) {
  PlyHeader header;
  header.encoding = PlyEncoding::kBinaryBigEndian;
  header.elements.push_back({"vertex", 2, {{"x", ScalarType::kFloat32, false, ScalarType::kUint8},
                                           {"skip", ScalarType::kUint16, false, ScalarType::kUint8}}, 0});
  header.elements.push_back({"face", 1, {{"vertex_indices", ScalarType::kUint32, true, ScalarType::kUint8},
                                         {"face_id", ScalarType::kInt32, false, ScalarType::kUint8}}, 0});
  std::string file = FormatPlyHeader(header);
  auto put = [&](ScalarType t, double v) {
    char b[8];
    StoreScalar(b, t, v, HostIsLittleEndian());
    file.append(b, ScalarSize(t));
  };
  put(ScalarType::kFloat32, 1.5), put(ScalarType::kUint16, 9), put(ScalarType::kFloat32, -2.0), put(ScalarType::kUint16, 9);
  put(ScalarType::kUint8, 3), put(ScalarType::kUint32, 1), put(ScalarType::kUint32, 0), put(ScalarType::kUint32, 1);
  put(ScalarType::kInt32, 7);
  PlyHeader parsed;
  ASSERT_TRUE(ParsePlyHeader("be.ply", file, &parsed).ok());
  PlyBodyReader reader("be.ply", file, parsed);
  std::vector<double> x(2), id(1);
  std::vector<double> list;
  ASSERT_TRUE(reader.Read(0, {{0, x.data(), 1, 10.0}}).ok());
  ASSERT_TRUE(reader.Read(1, {{1, id.data(), 1, 1.0}}, 0, [&](uint64_t, const double* v, size_t n, std::string*) {
                list.assign(v, v + n);
                return true;
              }).ok());
  EXPECT_EQ(x, (std::vector<double>{15.0, -20.0}));
  EXPECT_EQ(list, (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(id[0], 7.0);
}

TEST(PlyBodyReader, TruncatedAndNonNumericDataNameWhere) {
  const char kBody[] = "\x03\x01\x00\x00\x00\x02\x00\x00\x00\x03\x00\x00\x00\x03";  // face 1: count only
  const std::string truncated =
      "ply\nformat binary_little_endian 1.0\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n" +
      std::string(kBody, sizeof(kBody) - 1);
  PlyHeader header;
  ASSERT_TRUE(ParsePlyHeader("t.ply", truncated, &header).ok());
  PlyBodyReader reader("t.ply", truncated, header);
  const Status s = reader.Read(0, {}, 0, [](uint64_t, const double*, size_t, std::string*) { return true; });
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(s.message(), HasSubstr("t.ply: byte"));
  EXPECT_THAT(s.message(), HasSubstr("item 1"));
  EXPECT_THAT(s.message(), HasSubstr("truncated"));

  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nend_header\n1 2\n3 oops\n";
  ASSERT_TRUE(ParsePlyHeader("n.ply", ascii, &header).ok());
  PlyBodyReader ascii_reader("n.ply", ascii, header);
  const Status n = ascii_reader.Read(0, {});
  EXPECT_THAT(n.message(), HasSubstr("n.ply: line 8: element 'vertex' item 1, property 'y': expected a number, found 'oops'"));
}

}  // namespace
}  // namespace cadinspect
