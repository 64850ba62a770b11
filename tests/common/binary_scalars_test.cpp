#include "common/binary_scalars.h"

#include <string>
#include <vector>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(Scalars, StoreLoadRoundTripInBothByteOrders) {
  const ScalarType types[] = {ScalarType::kInt8, ScalarType::kUint8, ScalarType::kInt16, ScalarType::kUint16,
                              ScalarType::kInt32, ScalarType::kUint32, ScalarType::kFloat32, ScalarType::kFloat64};
  const double value = 100.0;  // representable by every type
  for (ScalarType t : types) {
    for (bool swap : {false, true}) {
      char buffer[8] = {};
      StoreScalar(buffer, t, value, swap);
      EXPECT_EQ(LoadScalar(buffer, t, swap), value);
    }
  }
  char buffer[4];
  StoreScalar(buffer, ScalarType::kUint32, 1.0, true);  // big endian 1 = 00 00 00 01
  EXPECT_EQ(buffer[3], 1);
  EXPECT_EQ(buffer[0], 0);
  StoreScalar(buffer, ScalarType::kUint8, 300.0, false);  // saturates, never wraps
  EXPECT_EQ(LoadScalar(buffer, ScalarType::kUint8, false), 255.0);
}

TEST(DecodeBinaryColumns, MatchesPerRecordDecodeAcrossBlocks) {
  // 20000 records span several 8192-record blocks, so the parallel split is exercised.
  const size_t n = 20000;
  const size_t stride = 4 + 8 + 2;  // float, double, short
  std::string data(n * stride, '\0');
  for (size_t i = 0; i < n; ++i) {
    StoreScalar(&data[i * stride], ScalarType::kFloat32, 0.5 * static_cast<double>(i), true);
    StoreScalar(&data[i * stride + 4], ScalarType::kFloat64, -static_cast<double>(i) / 3.0, true);
    StoreScalar(&data[i * stride + 12], ScalarType::kInt16, static_cast<double>(i % 1000) - 500, true);
  }
  std::vector<double> out(3 * n, 0.0);
  const BinaryColumn columns[] = {{0, ScalarType::kFloat32, out.data(), 3, 2.0},
                                  {4, ScalarType::kFloat64, out.data() + 1, 3, 1.0},
                                  {12, ScalarType::kInt16, out.data() + 2, 3, 1.0}};
  DecodeBinaryColumns(data.data(), n, stride, true, columns);
  for (size_t i = 0; i < n; ++i) {
    ASSERT_EQ(out[3 * i], static_cast<double>(i));  // 0.5 i is exact in float for i < 2^24, times scale 2
    ASSERT_EQ(out[3 * i + 1], -static_cast<double>(i) / 3.0);
    ASSERT_EQ(out[3 * i + 2], static_cast<double>(i % 1000) - 500);
  }
}

}  // namespace
}  // namespace cadinspect
