#include "common/units.h"

namespace cadinspect {

const char* ToString(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre: return "mm";
    case LengthUnit::kCentimetre: return "cm";
    case LengthUnit::kMetre: return "m";
    case LengthUnit::kInch: return "in";
  }
  return "mm";
}

bool FromString(const std::string& text, LengthUnit* unit) {
  for (LengthUnit u : {LengthUnit::kMillimetre, LengthUnit::kCentimetre, LengthUnit::kMetre,
                       LengthUnit::kInch}) {
    if (text == ToString(u)) {
      *unit = u;
      return true;
    }
  }
  return false;
}

double MillimetresPer(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre: return 1.0;
    case LengthUnit::kCentimetre: return 10.0;
    case LengthUnit::kMetre: return 1000.0;
    case LengthUnit::kInch: return 25.4;
  }
  return 1.0;
}

}  // namespace cadinspect
