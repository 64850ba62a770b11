// The AP242 editions of the NIST PMI test models (their own test: each costs seconds of
// OpenCASCADE reading and classification): every face on our NURBS, outward normals.
#include "tests/cad/occt_model_checks.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

class Ap242Data : public ::testing::TestWithParam<testing::RealModel> {};

TEST_P(Ap242Data, FaceCountsNurbsAndOutwardNormals) { testing::CheckRealModel(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    SharedRealData, Ap242Data,
    ::testing::Values(
        testing::RealModel{"realdata/nist-pmi-ap242/nist_ctc_01_asme1_ap242-e1.stp", OcctFormat::kStep, 117, true},
        // The RC edition of the same part checks its normals (the solid classifier costs seconds).
        testing::RealModel{"realdata/nist-pmi-ap242/nist_ctc_02_asme1_ap242-e2.stp", OcctFormat::kStep, 637, false},
        testing::RealModel{"realdata/nist-pmi-ap242/nist_ftc_06_asme1_ap242-e2.stp", OcctFormat::kStep, 187, true},
        testing::RealModel{"realdata/nist-pmi-ap242/nist_ftc_10_asme1_ap242-e2.stp", OcctFormat::kStep, 282, true}),
    [](const auto& info) { return testing::RealModelName(info.param); });

}  // namespace
}  // namespace cadinspect
