#include "common/binary_scalars.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace cadinspect {
namespace {

template <typename T>
T LoadAs(const char* p, bool swap_bytes) {
  using U = std::conditional_t<sizeof(T) == 1, uint8_t,
            std::conditional_t<sizeof(T) == 2, uint16_t,
            std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
  U u;
  std::memcpy(&u, p, sizeof(U));
  if (swap_bytes) {
    if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
    if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(U) == 8) u = __builtin_bswap64(u);
  }
  return std::bit_cast<T>(u);
}

template <typename T>
void StoreAs(char* p, T v, bool swap_bytes) {
  using U = std::conditional_t<sizeof(T) == 1, uint8_t,
            std::conditional_t<sizeof(T) == 2, uint16_t,
            std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
  U u = std::bit_cast<U>(v);
  if (swap_bytes) {
    if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
    if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(U) == 8) u = __builtin_bswap64(u);
  }
  std::memcpy(p, &u, sizeof(U));
}

template <typename T>
T SaturatedRound(double v) {
  if (std::is_floating_point_v<T>) return static_cast<T>(v);
  if (!(v == v)) return T(0);
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  return static_cast<T>(std::clamp(std::nearbyint(v), lo, hi));
}

// One column over records [begin, end): the switch on the type is outside the loop.
template <typename T>
void DecodeColumn(const char* data, size_t begin, size_t end, size_t stride, bool swap_bytes,
                  const BinaryColumn& c) {
  const char* p = data + begin * stride + c.offset;
  double* out = c.out + begin * c.out_stride;
  const double scale = c.scale;
  if (!swap_bytes) {
    for (size_t i = begin; i < end; ++i, p += stride, out += c.out_stride) {
      *out = static_cast<double>(LoadAs<T>(p, false)) * scale;
    }
  } else {
    for (size_t i = begin; i < end; ++i, p += stride, out += c.out_stride) {
      *out = static_cast<double>(LoadAs<T>(p, true)) * scale;
    }
  }
}

}  // namespace

size_t ScalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kFloat64: return 8;
  }
  return 0;
}

double LoadScalar(const char* p, ScalarType type, bool swap_bytes) {
  switch (type) {
    case ScalarType::kInt8: return LoadAs<int8_t>(p, false);
    case ScalarType::kUint8: return LoadAs<uint8_t>(p, false);
    case ScalarType::kInt16: return LoadAs<int16_t>(p, swap_bytes);
    case ScalarType::kUint16: return LoadAs<uint16_t>(p, swap_bytes);
    case ScalarType::kInt32: return LoadAs<int32_t>(p, swap_bytes);
    case ScalarType::kUint32: return LoadAs<uint32_t>(p, swap_bytes);
    case ScalarType::kFloat32: return LoadAs<float>(p, swap_bytes);
    case ScalarType::kFloat64: return LoadAs<double>(p, swap_bytes);
  }
  return 0.0;
}

void StoreScalar(char* p, ScalarType type, double v, bool swap_bytes) {
  switch (type) {
    case ScalarType::kInt8: return StoreAs(p, SaturatedRound<int8_t>(v), false);
    case ScalarType::kUint8: return StoreAs(p, SaturatedRound<uint8_t>(v), false);
    case ScalarType::kInt16: return StoreAs(p, SaturatedRound<int16_t>(v), swap_bytes);
    case ScalarType::kUint16: return StoreAs(p, SaturatedRound<uint16_t>(v), swap_bytes);
    case ScalarType::kInt32: return StoreAs(p, SaturatedRound<int32_t>(v), swap_bytes);
    case ScalarType::kUint32: return StoreAs(p, SaturatedRound<uint32_t>(v), swap_bytes);
    case ScalarType::kFloat32: return StoreAs(p, static_cast<float>(v), swap_bytes);
    case ScalarType::kFloat64: return StoreAs(p, v, swap_bytes);
  }
}

bool HostIsLittleEndian() { return std::endian::native == std::endian::little; }

void DecodeBinaryColumns(const char* data, size_t count, size_t stride, bool swap_bytes,
                         std::span<const BinaryColumn> columns) {
  // Blocks small enough that a block's records stay in L2 while every column passes over it.
  constexpr size_t kBlock = 8192;
  const size_t blocks = (count + kBlock - 1) / kBlock;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t b = r.begin(); b != r.end(); ++b) {
      const size_t begin = b * kBlock;
      const size_t end = std::min(count, begin + kBlock);
      for (const BinaryColumn& c : columns) {
        switch (c.type) {
          case ScalarType::kInt8: DecodeColumn<int8_t>(data, begin, end, stride, false, c); break;
          case ScalarType::kUint8: DecodeColumn<uint8_t>(data, begin, end, stride, false, c); break;
          case ScalarType::kInt16: DecodeColumn<int16_t>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kUint16: DecodeColumn<uint16_t>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kInt32: DecodeColumn<int32_t>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kUint32: DecodeColumn<uint32_t>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kFloat32: DecodeColumn<float>(data, begin, end, stride, swap_bytes, c); break;
          case ScalarType::kFloat64: DecodeColumn<double>(data, begin, end, stride, swap_bytes, c); break;
        }
      }
    }
  });
}

}  // namespace cadinspect
