#pragma once
// Fixed-stride binary records of point and mesh files (PLY binary, PCD binary): scalar types,
// byte order, and decoding column by column.

#include <cstddef>
#include <span>

namespace cadinspect {

// Scalar types of binary point/mesh files (PLY char..double, PCD I1..F8).
enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };
size_t ScalarSize(ScalarType type);
// Reads one scalar at p (unaligned) of the given type; swap_bytes for the other endianness.
double LoadScalar(const char* p, ScalarType type, bool swap_bytes);
// Writes v as the given type at p (integers rounded to nearest and saturated).
void StoreScalar(char* p, ScalarType type, double v, bool swap_bytes);
// True when this machine stores numbers little-endian.
bool HostIsLittleEndian();

// One column of fixed-stride binary records: the scalar at byte `offset` of each record,
// multiplied by scale, goes to out[i * out_stride] for record i.
struct BinaryColumn {
  size_t offset = 0;
  ScalarType type = ScalarType::kFloat32;
  double* out = nullptr;
  size_t out_stride = 1;
  double scale = 1.0;
};
// Decodes count records of stride bytes starting at data (the caller has checked that
// count * stride bytes exist). Runs over blocks of records in parallel (TBB).
void DecodeBinaryColumns(const char* data, size_t count, size_t stride, bool swap_bytes,
                         std::span<const BinaryColumn> columns);

}  // namespace cadinspect
