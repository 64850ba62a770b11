#include "common/number_format.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <utility>

namespace cadinspect {

void AppendDouble(std::string* out, double v) {
  char buffer[32];
  if (std::isnan(v)) {
    out->append("nan");
    return;
  }
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), v);
  out->append(buffer, ptr);
}

namespace {

// "00".."99": two digits per division.
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// AppendFixed's text for finite |v| < 1e9 into p (room for 32 characters); returns the end.
// The number of decimals is a constant, so every division below is a multiplication.
template <int kDecimals>
char* WriteFixed(char* p, double v) {
  constexpr uint64_t kUnit = [] {
    uint64_t unit = 1;
    for (int k = 0; k < kDecimals; ++k) unit *= 10;
    return unit;
  }();
  const long long scaled = std::llrint(v * static_cast<double>(kUnit));  // ties to even, as to_chars
  if (std::signbit(v)) *p++ = '-';
  const uint64_t magnitude = static_cast<uint64_t>(scaled < 0 ? -scaled : scaled);
  p = std::to_chars(p, p + 20, magnitude / kUnit).ptr;
  if constexpr (kDecimals > 0) {
    uint64_t fraction = magnitude % kUnit;
    *p = '.';
    char* digit = p + kDecimals;  // the last decimal; filled from the right
    int left = kDecimals;
    for (; left >= 2; left -= 2, digit -= 2, fraction /= 100) std::memcpy(digit - 1, kDigitPairs + 2 * (fraction % 100), 2);
    if (left == 1) *digit = static_cast<char>('0' + fraction);
    p += kDecimals + 1;
  }
  return p;
}

template <int... kDecimals>
char* WriteFixedAny(char* p, double v, int decimals, std::integer_sequence<int, kDecimals...>) {
  char* end = p;
  ((decimals == kDecimals ? (end = WriteFixed<kDecimals>(p, v), true) : false) || ...);
  return end;
}

}  // namespace

char* WriteFixed(char* p, double v, int decimals) {
  decimals = std::clamp(decimals, 0, 9);
  if (!(std::abs(v) < 1e9)) return std::to_chars(p, p + kMaxFixedChars, v, std::chars_format::fixed, decimals).ptr;
  return WriteFixedAny(p, v, decimals, std::make_integer_sequence<int, 10>());
}

char* WriteFixedTrimmed(char* p, double v, int decimals) {
  char* end = WriteFixed(p, v, decimals);
  if (std::find(p, end, '.') != end) {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
  }
  return end;
}

void AppendFixed(std::string* out, double v, int decimals) {
  char buffer[kMaxFixedChars];
  out->append(buffer, WriteFixed(buffer, v, decimals));
}

void AppendFixedTrimmed(std::string* out, double v, int decimals) {
  char buffer[kMaxFixedChars];
  out->append(buffer, WriteFixedTrimmed(buffer, v, decimals));
}

namespace {

constexpr auto kPowersOfTen = [] {
  std::array<uint64_t, 18> p{};
  p[0] = 1;
  for (size_t k = 1; k < p.size(); ++k) p[k] = p[k - 1] * 10;
  return p;
}();
// 5^k for k in [0, 27] (5^27 < 2^64).
constexpr int kMaxScale = 27;
constexpr auto kPowersOfFive = [] {
  std::array<uint64_t, kMaxScale + 1> p{};
  p[0] = 1;
  for (int k = 1; k <= kMaxScale; ++k) p[k] = p[k - 1] * 5;
  return p;
}();

// x = |v| * 10^k = mantissa * 5^k * 2^(binary_exponent + k) (|v| = mantissa *
// 2^binary_exponent), exactly in 128 bits for k in [0, 27]: its integer part (saturated at
// 2^64 - 1) and its nearest integer. False for other k and for exact ties (to_chars decides).
bool ScaleExactly(uint64_t mantissa, int binary_exponent, int k, uint64_t* whole, uint64_t* nearest) {
  if (k < 0 || k > kMaxScale) return false;
  constexpr uint64_t kSaturated = ~uint64_t{0};
  const unsigned __int128 product = static_cast<unsigned __int128>(mantissa) * kPowersOfFive[k];  // < 2^117
  const int shift = -(binary_exponent + k);
  if (shift <= 0) {  // an integer
    *whole = *nearest = -shift >= 64 || (product >> (64 + shift)) ? kSaturated : static_cast<uint64_t>(product << -shift);
    return true;
  }
  if (shift >= 118) {  // below 1/2
    *whole = *nearest = 0;
    return true;
  }
  const unsigned __int128 half = static_cast<unsigned __int128>(1) << (shift - 1);
  const unsigned __int128 remainder = product & ((half << 1) - 1), integer = product >> shift;
  if (remainder == half) return false;
  *whole = integer >> 64 ? kSaturated : static_cast<uint64_t>(integer);
  *nearest = *whole == kSaturated ? kSaturated : *whole + (remainder > half);
  return true;
}

// AppendGeneral's text into p (40 characters); nullptr where to_chars must decide.
char* WriteGeneral(char* p, double v, int precision) {
  if (!std::isfinite(v) || v == 0.0 || precision < 0 || precision > 17) return nullptr;
  const int digits = std::max(precision, 1);
  const uint64_t bits = std::bit_cast<uint64_t>(v);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased == 0) return nullptr;  // subnormal
  const uint64_t mantissa = (bits & ((uint64_t{1} << 52) - 1)) | (uint64_t{1} << 52);
  const int binary_exponent = biased - 1075;  // |v| = mantissa * 2^binary_exponent
  // Decimal exponent of |v|: floor((binary_exponent + 52) * log10 2) is it or one less; it is
  // right when x = |v| * 10^(digits - 1 - exponent) lies in [10^(digits-1), 10^digits). Then n,
  // x rounded, is in [10^(digits-1), 10^digits] (the upper end when 9.99..95 rounds up).
  int exponent = ((binary_exponent + 52) * 78913) >> 18;
  uint64_t whole = 0, n = 0;
  for (int attempt = 0;; ++attempt) {
    if (attempt == 3 || !ScaleExactly(mantissa, binary_exponent, digits - 1 - exponent, &whole, &n)) return nullptr;
    if (whole >= kPowersOfTen[digits]) ++exponent;
    else if (whole < kPowersOfTen[digits - 1]) --exponent;
    else break;
  }
  if (n == kPowersOfTen[digits]) {
    n /= 10;
    ++exponent;
  }
  char text[24];
  int length = static_cast<int>(std::to_chars(text, text + sizeof(text), n).ptr - text);  // == digits
  while (length > 1 && text[length - 1] == '0') --length;
  if (v < 0.0) *p++ = '-';
  if (exponent < -4 || exponent >= digits) {  // d.ddde+XX
    *p++ = text[0];
    if (length > 1) {
      *p++ = '.';
      p = std::copy(text + 1, text + length, p);
    }
    *p++ = 'e';
    *p++ = exponent < 0 ? '-' : '+';
    const int e = std::abs(exponent);
    if (e < 10) *p++ = '0';
    return std::to_chars(p, p + 4, e).ptr;
  }
  if (exponent < 0) {  // 0.000ddd
    *p++ = '0';
    *p++ = '.';
    p = std::fill_n(p, -exponent - 1, '0');
    return std::copy(text, text + length, p);
  }
  const int integer_digits = exponent + 1;  // ddd[.ddd], the integer part padded with zeros
  p = std::copy(text, text + std::min(length, integer_digits), p);
  if (length <= integer_digits) return std::fill_n(p, integer_digits - length, '0');
  *p++ = '.';
  return std::copy(text + integer_digits, text + length, p);
}

}  // namespace

void AppendGeneral(std::string* out, double v, int precision) {
  // to_chars' text has at most precision digits, a sign and "0.000" or "e-308" around them.
  char buffer[kMaxFixedChars + 32];
  char* end = WriteGeneral(buffer, v, precision);
  if (!end) {
    const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::general, precision);
    if (r.ec != std::errc()) {  // a precision of hundreds of digits
      std::string text(static_cast<size_t>(precision) + 16, '\0');
      text.resize(static_cast<size_t>(
          std::to_chars(text.data(), text.data() + text.size(), v, std::chars_format::general, precision).ptr - text.data()));
      out->append(text);
      return;
    }
    end = r.ptr;
  }
  out->append(buffer, end);
}

std::string FormatSignedMm(double value_mm, int decimals) {
  if (std::isnan(value_mm)) return "n/a";
  // Avoid "-0.000" for values that round to zero.
  const double scale = std::pow(10.0, decimals);
  if (std::fabs(value_mm) * scale < 0.5) value_mm = 0.0;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%+.*f", decimals, value_mm);
  return buf;
}

}  // namespace cadinspect
