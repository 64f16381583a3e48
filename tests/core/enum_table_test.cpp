#include "core/enum_table.hpp"

#include <gtest/gtest.h>

#include "core/spec.hpp"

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

// Every table row: its name parses back to its value, and names are unique.
template <class E>
void check_table(std::span<const EnumEntry<E>> table) {
  for (const auto& e : table) {
    EXPECT_EQ(parse_enum(table, e.name, "k"), e.value) << e.name;
    if (!e.alias.empty()) {
      EXPECT_EQ(parse_enum(table, e.alias, "k"), e.value) << e.alias;
    }
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_EQ(enum_name(table, e.value), e.name);
  }
}

TEST(EnumTable, EveryRowRoundTrips) {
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
}

}  // namespace
}  // namespace dvrdiff
