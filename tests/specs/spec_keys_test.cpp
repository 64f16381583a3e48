// The key table (specs/spec_key_table.hpp) is the one place a key is spelled: these tests
// check the table's own shape, and that what is derived from it (the variant rules of
// merge_spec_patch) is what the spec means.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "specs/spec_key_table.hpp"

namespace dvrdiff {
namespace {

using detail::KeyKind;
using detail::KeyRow;

std::string error_of(const Json& j) {
  try {
    spec_from_json(j);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SpecKeys, EveryRowHangsFromAnObjectAndCanBeReadAndWritten) {
  std::set<std::string> objects = {""};
  for (const KeyRow& r : detail::key_rows()) {
    SCOPED_TRACE(r.path);
    EXPECT_TRUE(objects.count(r.parent)) << "parent " << r.parent << " comes later or not at all";
    EXPECT_EQ(r.parent.empty() ? r.key : r.parent + "." + r.key, r.path);
    switch (r.kind) {
      case KeyKind::Object: objects.insert(r.path); break;
      case KeyKind::Array:
        EXPECT_TRUE(r.size && r.resize);
        EXPECT_FALSE(r.items_expected.empty());
        objects.insert(r.path + "[]");
        break;
      case KeyKind::Value:
        EXPECT_TRUE(r.read && r.write);
        EXPECT_FALSE(r.reference.meaning.empty());
        break;
    }
  }
}

// Rows of one path in several variants (scene.volume.n for three generators, the surface's
// colour for BIN and ISO) must exclude each other, or a key would be read twice.
TEST(SpecKeys, AtMostOneRowOfAPathAppliesToAnySpec) {
  std::vector<Spec> specs = {default_spec()};
  for (const auto& info : preset_infos()) specs.push_back(preset_spec(info.name));
  for (const SpecKey& k : spec_keys()) specs.push_back(spec_from_json(k.context));
  for (const Spec& s : specs) {
    std::map<std::string, int> applying;
    for (const KeyRow& r : detail::key_rows())
      if (!r.applies || r.applies(s, 0)) ++applying[r.path];
    for (const auto& [path, n] : applying) EXPECT_LE(n, 1) << path;
  }
}

// A selector is read before the keys it selects, so their conditions see its new value.
TEST(SpecKeys, EverySelectorComesBeforeItsVariantItems) {
  for (const KeyRow& r : detail::key_rows()) {
    if (!r.selector) continue;
    bool seen = false;
    for (const KeyRow* sibling : detail::child_rows(r.parent)) {
      if (sibling == &r) seen = true;
      if (sibling->applies) EXPECT_TRUE(seen) << sibling->path << " before " << r.path;
    }
  }
}

// The variant rules merge_spec_patch follows, stated once more by hand: switching a
// selector drops exactly these items of the base.
TEST(SpecKeys, VariantsAreTheSelectorsAndTheirItems) {
  const std::vector<std::tuple<std::string, std::string, std::vector<std::string>>> expected = {
      {"view", "projection", {"parallel_extent", "fov"}},
      {"reconstruction.interpolation", "filter", {"continuity", "ef", "interpolating", "parameter"}},
      {"reconstruction.sampling", "pattern",
       {"step", "origin", "jitter", "jitter_seed", "faces", "spacing", "orientation", "first_slice"}},
      {"reconstruction.footprint", "profile", {"radius", "sigma", "table_size", "sheet_buffer", "low_pass"}},
      {"classification.surface", "type", {"range", "color", "opacity", "contours", "boundaries"}},
      {"gradient", "method", {"centdiff_scale", "continuity", "ef", "parameter"}},
      {"color_lighting", "integration", {"constant"}},
      {"color_lighting.lighting", "model",
       {"ambient", "diffuse", "specular", "shininess", "two_sided", "depth_cue"}},
      {"color_lighting.opacity_correction", "convention", {"unit"}},
  };
  const auto& variants = spec_variants();
  ASSERT_EQ(variants.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(variants[i].path, std::get<0>(expected[i]));
    EXPECT_EQ(variants[i].key, std::get<1>(expected[i]));
    EXPECT_EQ(variants[i].variant_items, std::get<2>(expected[i]));
  }
  // And the rule at work: CF over REG keeps no REG item.
  Json base = to_json(default_spec());
  const Json merged = merge_spec_patch(base, parse_set_override("reconstruction.sampling.pattern=CF"));
  EXPECT_FALSE(merged["reconstruction"]["sampling"].contains("step"));
  EXPECT_EQ(spec_from_json(merged).reconstruction.sampling.pattern, SamplingPattern::CellFace);
}

// A key of another variant is an unknown key; a key its row marks misplaced says why.
TEST(SpecKeys, KeysOutsideTheirVariantAreRefusedByName) {
  EXPECT_NE(error_of(Json::parse(R"({"reconstruction": {"sampling": {"pattern": "CF", "step": 1}}})"))
                .find("reconstruction.sampling: unknown key \"step\""),
            std::string::npos);
  EXPECT_EQ(error_of(Json::parse(R"({"algorithm": {"volpack_mode": "raw"}})")),
            "algorithm.volpack_mode: given with algorithm.engine raycast (expected only with "
            "algorithm.engine volpack)");
}

// The reference has always called region boundaries required; the parser now says so too.
TEST(SpecKeys, RegionBoundariesAreRequiredAsTheReferenceSays) {
  EXPECT_EQ(error_of(Json::parse(R"({"classification": {"surface": {"type": "RB"}}})")),
            "classification.surface.boundaries: missing (this key is required here)");
}

// Each range check is the row's: a value outside it names the key and the range in words.
TEST(SpecKeys, RangeMessagesNameTheKeyAndTheRange) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"reconstruction": {"sampling": {"step": 0}}})",
       "reconstruction.sampling.step: 0 (expected a finite number > 0)"},
      {R"({"image": {"width": 0}})", "image.width: 0 (expected an integer in [1, 16384])"},
      {R"({"scene": {"background": [0, 2, 0]}})", "scene.background[1]: 2 (expected a number in [0, 1])"},
      {R"({"classification": {"opacity": [[0, 0], [1, 1.5]]}})",
       "classification.opacity[1][1]: 1.5 (expected a number in [0, 1])"},
      {R"({"scene": {"lights": [{}, {"color": -1}]}})",
       "scene.lights[1].color[0]: -1 (expected a finite number >= 0)"},
      {R"({"reconstruction": {"termination": 0}})",
       "reconstruction.termination: 0 (expected an opacity in (0, 1]; 1 = none)"},
  };
  for (const auto& [spec, message] : cases) EXPECT_EQ(error_of(Json::parse(spec)), message) << spec;
}

}  // namespace
}  // namespace dvrdiff
