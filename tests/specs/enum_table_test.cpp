#include "base/enum_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "specs/spec.hpp"
#include "tests/support/enum_table_check.hpp"

namespace dvrdiff {
namespace {

TEST(EnumTable, ParsesNamesAliasesAndCase) {
  EXPECT_EQ(parse_enum<PipelineOrder>(kPipelineOrders, "COLOR_OW", "k"),
            PipelineOrder::ColorOpacityWeighted);
  EXPECT_EQ(parse_enum<PipelineOrder>(kPipelineOrders, "COLOR-OW", "k"),
            PipelineOrder::ColorOpacityWeighted);
  EXPECT_EQ(parse_enum<PipelineOrder>(kPipelineOrders, "data", "k"), PipelineOrder::Data);
}

TEST(EnumTable, UnknownValueSuggestsTheClosestName) {
  try {
    parse_enum<PipelineOrder>(kPipelineOrders, "COLR", "pipeline_order");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Spec);
    EXPECT_STREQ(e.what(),
                 "pipeline_order: unknown value \"COLR\"; did you mean \"COLOR\"? expected DATA, "
                 "COLOR, COLOR_OW");
  }
  try {
    parse_enum<PipelineOrder>(kPipelineOrders, "zebra", "pipeline_order");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "pipeline_order: unknown value \"zebra\" expected DATA, COLOR, COLOR_OW");
  }
}

TEST(EnumTable, EditDistance) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "SAME"), 0u);
  EXPECT_EQ(closest_match("reconstrution", {"reconstruction", "classification"}), "reconstruction");
  EXPECT_EQ(closest_match("zzzz", {"reconstruction", "classification"}), "");
}

TEST(EnumTable, EveryRowRoundTrips) {
  using test::check_table;
  check_table<Projection>(kProjections);
  check_table<OpticalModel>(kOpticalModels);
  check_table<DataLocation>(kDataLocations);
  check_table<FilterKind>(kFilterKinds);
  check_table<SamplingPattern>(kSamplingPatterns);
  check_table<FootprintProfile>(kFootprintProfiles);
  check_table<ColorDomain>(kColorDomains);
  check_table<SurfaceType>(kSurfaceTypes);
  check_table<GradientMethod>(kGradientMethods);
  check_table<PipelineOrder>(kPipelineOrders);
  check_table<ColorIntegration>(kColorIntegrations);
  check_table<CompositingDirection>(kCompositingDirections);
  check_table<CompositeColor>(kCompositeColors);
  check_table<CompositingEquation>(kCompositingEquations);
  check_table<OpacityPrecision>(kOpacityPrecisions);
  check_table<OpacityCorrection>(kOpacityCorrections);
  check_table<Engine>(kEngines);
  check_table<ScalarType>(kScalarTypes);
  check_table<Generator>(kGenerators);
  check_table<CellFaces>(kCellFaces);
  check_table<FirstSlice>(kFirstSlices);
  check_table<RegularOrigin>(kRegularOrigins);
  check_table<SliceOrientation>(kSliceOrientations);
  check_table<ScalingTarget>(kScalingTargets);
  check_table<SurfaceCombine>(kSurfaceCombines);
  check_table<GradientUnits>(kGradientUnits);
  check_table<LightingModel>(kLightingModels);
  check_table<ViewUnits>(kViewUnits);
  check_table<VolpackMode>(kVolpackModes);
  check_table<GeometryRule>(kGeometryRules);
  check_table<VolumeFormat>(kVolumeFormats);
  check_table<Endian>(kEndians);
  check_table<Lattice>(kLattices);
  check_table<RampAxis>(kRampAxes);
  check_table<CheckerRule>(kCheckerRules);
  check_table<Boundary>(kBoundaries);
  check_table<GridKind>(kGridKinds);
  // (The tables of other modules are checked in their own tests: kEmptySpaceMethods and
  // kBoxMerges in tests/raycast, kNrrdEncodings in tests/data, kReportForms in tests/metrics.)
}

}  // namespace
}  // namespace dvrdiff
