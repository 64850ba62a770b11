#pragma once
// result.qif: the inspection as a QIF 3.0 Results document (ISO 23952, "Quality Information
// Framework (QIF) — An integrated model for manufacturing quality information"), for the
// metrology and SPC programs downstream. Every CAD face is a surface feature; its deviation
// band is a surface-profile characteristic (zone = upper - lower, outer disposition = upper,
// measured value = the zone width, centred as the tolerance zone, that holds the face's
// non-outlier points; worst positive / negative deviations = max / min), its form
// tolerance (flatness, cylindricity, circularity, sphericity, profile) a form characteristic
// measured by the robust form fit's peak-to-valley. Statuses are the inspection's own
// (PASS / REWORK / FAIL, INDETERMINATE for INCONCLUSIVE, NOT_ANALYZED for faces not
// inspected): a band may hold its status with a few points beyond it (the tolerance's
// max_out_of_band_fraction). The document is tied to the part by the CAD model (Product) and
// the serial number (ActualComponent). Byte-deterministic like the other result files.

#include <string>

#include "inspect/inspection_result.h"

namespace cadinspect {

inline constexpr const char* kResultQifName = "result.qif";

// The QIF document (UTF-8 XML, LF line ends, trailing newline).
std::string QifResultsText(const InspectionResult& result);

}  // namespace cadinspect
