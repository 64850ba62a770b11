#pragma once
// Length units of input files (everything inside CADInspect is millimetres) and angle units.

#include <numbers>
#include <string>

namespace cadinspect {

enum class LengthUnit { kMillimetre, kCentimetre, kMetre, kInch };

const char* ToString(LengthUnit unit);  // "mm", "cm", "m", "in"
bool FromString(const std::string& text, LengthUnit* unit);
// Millimetres per one unit (in -> 25.4).
double MillimetresPer(LengthUnit unit);

// Angles: degrees in names, options and files (`_deg`), radians inside the trigonometry.
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline double DegFromRad(double rad) { return rad * kDegPerRad; }
inline double RadFromDeg(double deg) { return deg * (std::numbers::pi / 180.0); }

}  // namespace cadinspect
