// make_plan() decides what a frame computes; the engines use its plan unchanged, so what
// `dvrdiff plan` prints from a spec alone is what a render does, or says what it depends on.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "pipeline/camera.hpp"
#include "pipeline/plan.hpp"
#include "specs/spec_json.hpp"

namespace dvrdiff {
namespace {

bool mentions(const Plan& plan, const std::string& text) {
  for (const std::string& line : plan.describe())
    if (line.find(text) != std::string::npos) return true;
  return false;
}

TEST(Plan, EmptySpaceBoundsFollowTheGrid) {
  const Spec generated = default_spec();
  const Plan regular = make_plan(generated, RenderOptions{});
  EXPECT_TRUE(regular.empty_space);
  EXPECT_TRUE(regular.empty_space_note.empty());

  // A volume file's grid is not known from the spec: the plan says what the bounds depend on.
  const Spec file = spec_from_json(Json::parse(R"({"scene": {"volume": {"file": "head.nrrd"}}})"));
  const Plan unknown = make_plan(file, RenderOptions{});
  EXPECT_TRUE(unknown.empty_space);
  EXPECT_TRUE(mentions(unknown, "a rectilinear grid turns them off"));

  // The engines pass their volume's grid.
  const Plan rectilinear = make_plan(file, RenderOptions{}, GridKind::Rectilinear);
  EXPECT_FALSE(rectilinear.empty_space);
  EXPECT_TRUE(mentions(rectilinear, "empty-space bounds: no (rectilinear grids"));
  const Plan known = make_plan(file, RenderOptions{}, GridKind::Regular);
  EXPECT_TRUE(known.empty_space);
  EXPECT_TRUE(known.empty_space_note.empty());

  // reconstruction.geometry R asks for a regular grid (checked against the volume).
  const Spec asked = spec_from_json(
      Json::parse(R"({"scene": {"volume": {"file": "head.nrrd"}}, "reconstruction": {"geometry": "R"}})"));
  EXPECT_TRUE(make_plan(asked, RenderOptions{}).empty_space_note.empty());
}

// One principal axis for both engines (the ray caster's VS planes, the object-order
// traversal and sheets): the largest component in index units, ties to the lower axis.
TEST(Camera, PrincipalAxisIsTheLargestIndexComponentWithTiesToTheLowerAxis) {
  const std::array<double, 3> unit{1, 1, 1};
  EXPECT_EQ(principal_axis({0.6, 0.0, 0.8}, unit), 2);
  EXPECT_EQ(principal_axis({0.0, -1.0, 0.0}, unit), 1);
  EXPECT_EQ(principal_axis({0.6, 0.0, 0.8}, {1, 1, 2}), 0);  // 0.6 / 1 > 0.8 / 2
  const double h = std::sqrt(0.5);
  EXPECT_EQ(principal_axis({h, 0.0, h}, unit), 0);   // x and z tie
  EXPECT_EQ(principal_axis({0.0, h, -h}, unit), 1);  // y and z tie
  EXPECT_EQ(principal_axis({-h, h, 0.0}, unit), 0);  // x and y tie
}

}  // namespace
}  // namespace dvrdiff
