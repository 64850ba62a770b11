#pragma once
// A flat binary encoding of plain values, texts and arrays (the model cache's entries, the CAD
// reader's child-process replies): ByteWriter appends them in the host's byte order, ByteReader
// reads them back with every length checked against the bytes present, so a truncated or
// corrupt buffer ends in ok() == false, never in a read past its end or a huge allocation.

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace cadinspect {

// Types copied byte for byte: trivially copyable values and Eigen's fixed-size vectors (plain
// arrays of their scalar, though Eigen declares copy constructors).
template <typename T>
constexpr bool kPlainBytes = std::is_trivially_copyable_v<T>;
template <typename S, int R>
constexpr bool kPlainBytes<Eigen::Matrix<S, R, 1>> = sizeof(Eigen::Matrix<S, R, 1>) == R * sizeof(S);

class ByteWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(kPlainBytes<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  // A length (uint64) then the characters.
  void PutText(std::string_view text) {
    Put<uint64_t>(text.size());
    bytes_.append(text);
  }
  // A count (uint64) then the elements.
  template <typename T>
  void PutArray(const std::vector<T>& values) {
    static_assert(kPlainBytes<T>);
    Put<uint64_t>(values.size());
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }
  std::string& mutable_bytes() { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what ByteWriter wrote; ok() turns false at the first read that does not fit, and every
// later read then returns a default value.
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    static_assert(kPlainBytes<T>);
    T value{};
    if (!Take(sizeof(T))) return value;
    std::memcpy(static_cast<void*>(&value), bytes_.data() + pos_ - sizeof(T), sizeof(T));
    return value;
  }
  std::string GetText() {
    const auto n = Get<uint64_t>();
    if (!Take(n)) return {};
    return std::string(bytes_.substr(pos_ - n, n));
  }
  template <typename T>
  std::vector<T> GetArray() {
    const auto n = Get<uint64_t>();
    if (!ok_ || n > (bytes_.size() - pos_) / sizeof(T)) {
      ok_ = false;
      return {};
    }
    Take(n * sizeof(T));
    std::vector<T> values(n);
    if (n > 0) std::memcpy(static_cast<void*>(values.data()), bytes_.data() + pos_ - n * sizeof(T), n * sizeof(T));
    return values;
  }
  // The bytes not read yet.
  std::string_view rest() const { return bytes_.substr(pos_); }
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  bool Take(uint64_t n) {
    if (!ok_ || n > bytes_.size() - pos_) return ok_ = false;
    pos_ += n;
    return true;
  }
  std::string_view bytes_;
  size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace cadinspect
