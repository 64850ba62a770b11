#pragma once
// Length units of input files; everything inside CADInspect is millimetres.

#include <string>

namespace cadinspect {

enum class LengthUnit { kMillimetre, kCentimetre, kMetre, kInch };

const char* ToString(LengthUnit unit);  // "mm", "cm", "m", "in"
bool FromString(const std::string& text, LengthUnit* unit);
// Millimetres per one unit (in -> 25.4).
double MillimetresPer(LengthUnit unit);

}  // namespace cadinspect
