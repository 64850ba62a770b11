// libFuzzer target: a scan reader (PLY, PCD, XYZ/CSV: the file extension, fixed at build time by
// CADINSPECT_FUZZ_EXTENSION, picks it). Any input must end in a scan whose arrays agree or in a
// kInvalidInput naming the file (fuzz/fuzz_check.h).
#include "acquisition/scan_io.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return cadinspect::fuzz::Quiet(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cadinspect;
  const std::string path = fuzz::InputFile(data, size, CADINSPECT_FUZZ_EXTENSION);
  Scan scan;
  ScanReadInfo info;
  fuzz::CheckScanRead(path, ReadScan(path, ScanReadOptions(), &scan, &info), scan);
  return 0;
}
