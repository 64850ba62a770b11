#pragma once
// SHA-256 digests of input files (FIPS 180-4, "Secure Hash Standard"): what the history
// database records to tell whether two inspections saw the same scan, CAD and tolerances.

#include <string>

#include "common/status.h"

namespace cadinspect {

// Lower-case hex SHA-256 (64 characters) of the file's bytes. kInvalidInput naming the path
// when it cannot be read.
Status Sha256OfFile(const std::string& path, std::string* hex);
// Lower-case hex SHA-256 of bytes.
std::string Sha256OfBytes(const std::string& bytes);

}  // namespace cadinspect
