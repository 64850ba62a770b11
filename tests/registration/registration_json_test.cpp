#include "registration/registration_json.h"

#include <limits>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

RegistrationSummary Example() {
  RegistrationSummary s;
  s.termination = RegistrationSummary::Termination::kConverged;
  s.cad_from_scan = RigidTransform::FromTranslationEulerDeg({10, -20, 30}, {5, 10, 15});
  s.inlier_fraction = 0.75;
  s.median_residual_mm = 0.017;
  s.flags = {RegistrationFlag::kUnobservableDof};
  s.rotation_sigma_deg = std::numeric_limits<double>::infinity();
  return s;
}

// The output contract of issue 5: a 4x4 row-major cad_from_scan with p_in_cad = M p_in_scan,
// inlier_fraction, median_residual_mm, reliable and flags as strings.
TEST(RegistrationJson, HoldsTheContractFields) {
  nlohmann::json j;
  const RegistrationSummary s = Example();
  ToJson(s, &j);
  const Eigen::Matrix4d m = s.cad_from_scan.Matrix();
  ASSERT_EQ(j["cad_from_scan"].size(), 4u);
  EXPECT_DOUBLE_EQ(j["cad_from_scan"][0][3].get<double>(), m(0, 3));
  EXPECT_DOUBLE_EQ(j["cad_from_scan"][2][1].get<double>(), m(2, 1));
  EXPECT_DOUBLE_EQ(j["inlier_fraction"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j["median_residual_mm"].get<double>(), 0.017);
  EXPECT_FALSE(j["reliable"].get<bool>());
  EXPECT_EQ(j["flags"], nlohmann::json::array({"unobservable_dof"}));
  EXPECT_TRUE(j["rotation_sigma_deg"].is_null());  // infinite: JSON has no inf
}

TEST(RegistrationJson, WritesAndReadsBack) {
  const std::string path = testing::MakeTempDir() + "/pose.json";
  const RegistrationSummary s = Example();
  ASSERT_TRUE(WriteRegistrationJson(path, s).ok());
  RigidTransform back;
  bool reliable = true;
  ASSERT_TRUE(ReadRegistrationJson(path, &back, &reliable).ok());
  EXPECT_THAT(back.Matrix(), EigenNear(s.cad_from_scan.Matrix(), 1e-12));
  EXPECT_FALSE(reliable);
  const std::string bad = testing::MakeTempDir() + "/bad.json";
  ASSERT_TRUE(WriteFileAtomically(bad, "{\"cad_from_scan\": [[1, 0, 0]]}").ok());
  const Status st = ReadRegistrationJson(bad, &back);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("cad_from_scan must be 4 rows"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace cadinspect
