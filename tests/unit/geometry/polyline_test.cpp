// geometry::resample_equal_arc against closed forms.
#include "ftwire/geometry/polyline.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ftwire::geometry {
namespace {

TEST(Polyline, ResampleAnLShapeAtEqualArcLength) {
  // (0,0,0) → (3,0,0) → (3,1,0) with a repeated node: length 4, so 5 points land 1 apart.
  const std::vector<Vec3> l = {Vec3::Zero(), Vec3(1.5, 0, 0), Vec3(3, 0, 0), Vec3(3, 0, 0), Vec3(3, 1, 0)};
  std::string error;
  const auto r = resample_equal_arc(l, 5, error);
  ASSERT_TRUE(r) << error;
  ASSERT_EQ(r->size(), 5u);
  const Vec3 want[5] = {Vec3::Zero(), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0), Vec3(3, 1, 0)};
  for (int k = 0; k < 5; ++k) EXPECT_LT(((*r)[k] - want[k]).norm(), 1e-12) << "point " << k;
  // Through the corner: 9 points, 0.5 apart along the polyline.
  const auto r9 = resample_equal_arc(l, 9, error);
  ASSERT_TRUE(r9) << error;
  EXPECT_LT(((*r9)[7] - Vec3(3, 0.5, 0)).norm(), 1e-12);
  EXPECT_LT(((*r9)[5] - Vec3(2.5, 0, 0)).norm(), 1e-12);
}

TEST(Polyline, ResampleAnArcKeepsItsEndsAndSpacing) {
  std::vector<Vec3> arc;
  for (int i = 0; i <= 200; ++i) {
    const double t = M_PI * i / 200.0;
    arc.emplace_back(std::cos(t), std::sin(t), 0.0);
  }
  std::string error;
  const auto r = resample_equal_arc(arc, 11, error);
  ASSERT_TRUE(r) << error;
  EXPECT_EQ(r->front(), arc.front());
  EXPECT_EQ(r->back(), arc.back());
  for (int k = 0; k < 11; ++k) {
    const double t = M_PI * k / 10.0;  // equal arc on the unit circle: equal angle
    EXPECT_LT(((*r)[k] - Vec3(std::cos(t), std::sin(t), 0.0)).norm(), 1e-4) << "point " << k;
  }
}

TEST(Polyline, BadInputIsOneLine) {
  std::string error;
  EXPECT_FALSE(resample_equal_arc({Vec3::Zero()}, 5, error));
  EXPECT_NE(error.find("at least 2 points"), std::string::npos) << error;
  EXPECT_FALSE(resample_equal_arc({Vec3::Zero(), Vec3::UnitX()}, 1, error));
  EXPECT_FALSE(resample_equal_arc({Vec3::Zero(), Vec3::Zero()}, 5, error));
  EXPECT_NE(error.find("zero length"), std::string::npos) << error;
  EXPECT_FALSE(resample_equal_arc({Vec3::Zero(), Vec3::Constant(NAN)}, 5, error));
  EXPECT_NE(error.find("point 1 is not finite"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace ftwire::geometry
