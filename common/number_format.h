#pragma once
// Number text for the big CSV writers (dev.csv, points.csv, truth files): locale-free,
// through integer arithmetic where std::to_chars' precision forms are slow (a million-row CSV
// spends most of its time formatting numbers).

#include <string>

namespace cadinspect {

// Appends the shortest decimal text that reads back to exactly v ("nan", "inf", "-inf" for
// non-finite values).
void AppendDouble(std::string* out, double v);
// Appends v with `decimals` (0..9) digits after the point, through integer arithmetic (faster
// than std::to_chars(fixed): bench/bench_result_files). Same text as to_chars except
// that the last digit can differ by one where v * 10^decimals lies within ~1e-4 of a half
// unit (it is rounded to double first); |v| >= 1e9 and non-finite values ("nan", "inf",
// "-inf") go through to_chars.
void AppendFixed(std::string* out, double v, int decimals);
// AppendFixed's text written at p, which has room for kMaxFixedChars; returns its end.
inline constexpr int kMaxFixedChars = 320;  // "-", the 309 digits of DBL_MAX, ".", 9 decimals
char* WriteFixed(char* p, double v, int decimals);
// AppendFixed without the trailing zeros of the decimals, nor the point when none remain
// ("2.500" -> "2.5", "-3.000" -> "-3", "-0.000" -> "-0"): the same value in fewer bytes.
void AppendFixedTrimmed(std::string* out, double v, int decimals);
char* WriteFixedTrimmed(char* p, double v, int decimals);  // at p as WriteFixed
// Appends exactly std::to_chars(v, std::chars_format::general, precision)'s text (printf
// "%.<precision>g": `precision` significant digits, trailing zeros dropped, exponent form
// below 1e-4 and from 10^precision), faster (bench/bench_result_files): the digits are
// the exact product |v| * 10^k (k = precision - 1 - decimal exponent) in 128-bit integers,
// rounded. to_chars itself formats exact ties, zeros, non-finite and subnormal values,
// precision outside [0, 17] and k outside [0, 27] (|v| >= 10^precision or below
// ~10^(precision - 28)).
void AppendGeneral(std::string* out, double v, int precision);

// A length for people (reports, the viewer, verdict reasons): "+0.123" / "-0.045" with the
// given decimals, no unit; a value that rounds to zero is "+0.000", never "-0.000"; "n/a" for
// NaN.
std::string FormatSignedMm(double value_mm, int decimals = 3);

}  // namespace cadinspect
