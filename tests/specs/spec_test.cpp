#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"

namespace dvrdiff {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

Spec with(const std::vector<std::string>& sets, const std::string& preset = "levoy") {
  return load_spec(preset, sets);
}

TEST(Spec, DefaultRoundTripsThroughJson) {
  const Spec s = default_spec();
  const Json j = to_json(s);
  const Spec back = spec_from_json(j);
  EXPECT_EQ(back, s);
  EXPECT_EQ(to_json(back).dump(), j.dump());
}

// An empty (or null) preset names none: a study image can clear its base's preset.
TEST(Spec, EmptyPresetNamesNone) {
  for (const Json& preset : {Json(""), Json(nullptr)}) {
    Json file = Json::object();
    file["algorithm"]["preset"] = preset;
    file["image"]["width"] = 17;
    const Spec s = spec_from_layers(file, "test", {});
    Spec expected = default_spec();
    expected.image.width = 17;
    EXPECT_EQ(to_json(s).dump(), to_json(expected).dump()) << preset.dump();
  }
  EXPECT_NE(error_of([] { spec_from_layers(Json::parse(R"({"algorithm": {"preset": "nope"}})"), "test", {}); })
                .find("unknown preset"),
            std::string::npos);
}

TEST(Spec, EveryPresetRoundTripsThroughJsonText) {
  for (const auto& info : preset_infos()) {
    const Spec s = preset_spec(info.name);
    const std::string text = dump_spec(s);
    const Spec back = spec_from_json(Json::parse(text));
    EXPECT_EQ(back, s) << info.name;
    EXPECT_EQ(dump_spec(back), text) << info.name;
    EXPECT_EQ(s.algorithm.preset, info.name);
  }
}

// The paper's Tables 3 and 4, typed in independently of the preset definitions.
struct Row {
  const char* name;
  DataLocation location;
  PipelineOrder order;
  SamplingPattern sampling;
  ColorDomain tf;
  FootprintProfile footprint;
  SurfaceType surface;
  ColorIntegration integration;
  CompositingDirection direction;
  CompositeColor color;
  CompositingEquation equation;
};

TEST(Spec, PresetsFollowTables3And4) {
  using DL = DataLocation;
  using PO = PipelineOrder;
  using SP = SamplingPattern;
  using CD = ColorDomain;
  using FP = FootprintProfile;
  using ST = SurfaceType;
  using CI = ColorIntegration;
  using DIR = CompositingDirection;
  using CC = CompositeColor;
  using EQ = CompositingEquation;
  const Row rows[] = {
      {"levoy", DL::Cell, PO::Color, SP::Regular, CD::NonAssociative, FP::None, ST::IsoValue,
       CI::Discrete, DIR::FrontToBack, CC::Single, EQ::NonAssociated},
      {"coherent-projection", DL::Cell, PO::Data, SP::None, CD::NonAssociative, FP::CellProjection,
       ST::None, CI::Integrated, DIR::BackToFront, CC::Averaging, EQ::Associated},
      {"splatting", DL::Voxel, PO::Data, SP::None, CD::Associative, FP::Gaussian, ST::None,
       CI::Integrated, DIR::FrontToBack, CC::Single, EQ::Associated},
      {"shear-warp", DL::Cell, PO::Color, SP::CellFace, CD::NonAssociative, FP::None,
       ST::RegionBoundary, CI::Integrated, DIR::FrontToBack, CC::Single, EQ::NonAssociated},
      {"voltx", DL::Cell, PO::Color, SP::VolumeSlicing, CD::NonAssociative, FP::None, ST::Binary,
       CI::Integrated, DIR::FrontToBack, CC::Averaging, EQ::Associated},
      {"opacity-weighting", DL::Cell, PO::ColorOpacityWeighted, SP::Regular, CD::Associative,
       FP::None, ST::Binary, CI::Discrete, DIR::FrontToBack, CC::Single, EQ::Associated},
  };
  ASSERT_EQ(std::size(rows), preset_infos().size());
  for (const Row& r : rows) {
    const Spec s = preset_spec(r.name);
    EXPECT_EQ(s.reconstruction.data_location, r.location) << r.name;
    EXPECT_EQ(s.pipeline_order, r.order) << r.name;
    EXPECT_EQ(s.reconstruction.sampling.pattern, r.sampling) << r.name;
    EXPECT_EQ(s.classification.color_domain, r.tf) << r.name;
    EXPECT_EQ(s.reconstruction.footprint.profile, r.footprint) << r.name;
    EXPECT_EQ(s.classification.surface.type, r.surface) << r.name;
    EXPECT_EQ(s.color_lighting.integration, r.integration) << r.name;
    EXPECT_EQ(s.color_lighting.direction, r.direction) << r.name;
    EXPECT_EQ(s.color_lighting.composite_color, r.color) << r.name;
    EXPECT_EQ(s.color_lighting.equation, r.equation) << r.name;
  }
}

TEST(Spec, DefaultSceneIsThePapers) {
  const Spec s = preset_spec("splatting");
  EXPECT_EQ(s.scene.volume.source, VolumeSource::Generator);
  EXPECT_EQ(s.scene.volume.generator.generator, Generator::Checkerboard);
  EXPECT_EQ(s.scene.volume.generator.n, 3);
  EXPECT_EQ(s.image.width, 256);
  EXPECT_EQ(s.image.height, 256);
  EXPECT_EQ(s.view.projection, Projection::Parallel);
}

TEST(Spec, SetOverridesAndVariantSwitch) {
  const Spec s = with({"reconstruction.sampling.step=0.25", "image.width=64"});
  EXPECT_EQ(s.reconstruction.sampling.step, 0.25);
  EXPECT_EQ(s.image.width, 64);
  // Switching the variant drops the old variant's items (no "step" left behind for CF).
  const Spec cf = with({"reconstruction.sampling.step=0.25", "reconstruction.sampling.pattern=CF"});
  EXPECT_EQ(cf.reconstruction.sampling.pattern, SamplingPattern::CellFace);
  EXPECT_EQ(cf.reconstruction.sampling.step, 1.0);
  // A new generator replaces the whole volume.
  const Spec ramp = with({"scene.volume.generator=ramp"});
  EXPECT_EQ(ramp.scene.volume.generator.generator, Generator::Ramp);
  EXPECT_EQ(ramp.scene.volume.generator.n, 4);
  // Strings that are not JSON are taken as strings.
  EXPECT_EQ(with({"pipeline_order=DATA"}).pipeline_order, PipelineOrder::Data);
  EXPECT_EQ(with({"pipeline_order=\"COLOR_OW\""}).pipeline_order,
            PipelineOrder::ColorOpacityWeighted);
  const Spec lit = with({"color_lighting.lighting.model=phong", "color_lighting.lighting.ambient=0.5"});
  EXPECT_EQ(lit.color_lighting.lighting.model, LightingModel::Phong);
  EXPECT_EQ(lit.color_lighting.lighting.ambient, 0.5);
}

TEST(Spec, FileNamesAPresetAndOverridesIt) {
  const auto path = std::filesystem::temp_directory_path() / "dvrdiff_spec_test_override.json";
  {
    std::ofstream out(path);
    out << R"({"algorithm": {"preset": "voltx"}, "image": {"width": 32},
               "reconstruction": {"sampling": {"spacing": 0.5}}})";
  }
  const Spec s = load_spec(path.string());
  EXPECT_EQ(s.algorithm.preset, "voltx");
  EXPECT_EQ(s.reconstruction.sampling.pattern, SamplingPattern::VolumeSlicing);
  EXPECT_EQ(s.reconstruction.sampling.spacing, 0.5);
  EXPECT_EQ(s.image.width, 32);
  EXPECT_EQ(s.pipeline_order, PipelineOrder::Color);
  std::filesystem::remove(path);
}

// Each class of spec error, with its exact message.
TEST(SpecErrors, UnknownKeySuggestsTheClosest) {
  EXPECT_EQ(error_of([] { spec_from_json(Json::parse(R"({"reconstrution": {}})")); }),
            "spec: unknown key \"reconstrution\"; did you mean \"reconstruction\"? expected one "
            "of algorithm, classification, color_lighting, gradient, image, optical_model, "
            "pipeline_order, reconstruction, scene, view");
  EXPECT_EQ(error_of([] {
              spec_from_json(Json::parse(R"({"reconstruction": {"sampling": {"pattern": "CF", "step": 1}}})"));
            }),
            "reconstruction.sampling: unknown key \"step\" expected one of faces, pattern");
}

TEST(SpecErrors, WrongType) {
  EXPECT_EQ(error_of([] { with({"image.width=\"wide\""}); }),
            "preset levoy with --set overrides: image.width: \"wide\" (expected an integer)");
  EXPECT_EQ(error_of([] { spec_from_json(Json::parse(R"({"image": 3})")); }),
            "image: 3 (expected an object)");
  EXPECT_EQ(error_of([] { spec_from_json(Json::parse(R"({"scene": {"background": [1, 0]}})")); }),
            "scene.background: [1,0] (expected an array of 3 numbers)");
}

TEST(SpecErrors, OutOfRange) {
  EXPECT_EQ(error_of([] { spec_from_json(Json::parse(R"({"reconstruction": {"termination": 1.5}})")); }),
            "reconstruction.termination: 1.5 (expected an opacity in (0, 1]; 1 = none)");
  EXPECT_EQ(error_of([] { spec_from_json(Json::parse(R"({"reconstruction": {"sampling": {"step": -1}}})")); }),
            "reconstruction.sampling.step: -1 (expected a finite number > 0)");
  EXPECT_EQ(error_of([] { spec_from_json(Json::parse(R"({"image": {"width": 0}})")); }),
            "image.width: 0 (expected an integer in [1, 16384])");
  EXPECT_EQ(error_of([] {
              spec_from_json(Json::parse(R"({"classification": {"opacity": [[10, 0.5], [5, 0.2]]}})"));
            }),
            "classification.opacity[1][0]: 5 (expected values in nondecreasing order (previous is 10))");
}

TEST(SpecErrors, UnknownEnumValue) {
  EXPECT_EQ(error_of([] { spec_from_json(Json::parse(R"({"pipeline_order": "COLR"})")); }),
            "pipeline_order: unknown value \"COLR\"; did you mean \"COLOR\"? expected DATA, "
            "COLOR, COLOR_OW");
}

TEST(SpecErrors, ContradictoryItems) {
  EXPECT_EQ(error_of([] { with({"reconstruction.footprint.profile=GAUSSIAN"}); }),
            "preset levoy with --set overrides: reconstruction.footprint.profile: GAUSSIAN "
            "(expected NONE with algorithm.engine raycast: footprints belong to the splat engine)");
  EXPECT_EQ(error_of([] { with({"reconstruction.sampling.pattern=CF"}, "splatting"); }),
            "preset splatting with --set overrides: reconstruction.sampling.pattern: CF (expected "
            "NONE with algorithm.engine splat: object-order engines have no sampling pattern)");
  EXPECT_EQ(error_of([] { with({"reconstruction.termination=0.9"}, "coherent-projection"); }),
            "preset coherent-projection with --set overrides: reconstruction.termination: 0.9 "
            "(expected 1 with color_lighting.direction BF: back-to-front compositing cannot stop "
            "early)");
}

TEST(SpecErrors, UnknownPresetAndFile) {
  EXPECT_EQ(error_of([] { preset_spec("levoi"); }),
            "algorithm.preset: unknown preset \"levoi\"; did you mean \"levoy\"? expected levoy, "
            "coherent-projection, splatting, shear-warp, voltx, opacity-weighting");
  EXPECT_EQ(error_of([] { load_spec("splating"); }),
            "splating: no such spec file or preset; did you mean the preset \"splatting\"?");
}

TEST(SpecErrors, InvalidJsonNamesLineAndColumn) {
  const auto path = std::filesystem::temp_directory_path() / "dvrdiff_spec_test_bad.json";
  {
    std::ofstream out(path);
    out << "{\n  \"image\": {\"width\": 3,}\n}\n";
  }
  const std::string message = error_of([&] { load_spec(path.string()); });
  EXPECT_EQ(message, path.string() +
                         ": line 2, column 24: invalid JSON: syntax error while parsing object "
                         "key - unexpected '}'; expected string literal");
  std::filesystem::remove(path);
}

TEST(SpecErrors, BadSetSyntax) {
  EXPECT_EQ(error_of([] { with({"image.width"}); }),
            "--set image.width: expected path.to.key=value");
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

TEST(SpecJitter, IsAnRegItemInRangeRecordedInTheSpecAndRefusedWhereNothingReadsIt) {
  const Spec plain = with({});
  EXPECT_EQ(plain.reconstruction.sampling.jitter, 0.0);  // off by default
  const Json j = to_json(with({"reconstruction.sampling.jitter=0.5", "reconstruction.sampling.jitter_seed=9"}));
  EXPECT_EQ(j["reconstruction"]["sampling"]["jitter"], 0.5);
  EXPECT_EQ(j["reconstruction"]["sampling"]["jitter_seed"], 9);
  EXPECT_EQ(spec_from_json(j).reconstruction.sampling.jitter_seed, 9);  // round trip
  EXPECT_EQ(error_of([] { with({"reconstruction.sampling.jitter=1.5"}); }),
            "preset levoy with --set overrides: reconstruction.sampling.jitter: 1.5 (expected a fraction of the "
            "step in [0, 1]; 0 = no jitter)");
  EXPECT_EQ(error_of([] { with({"reconstruction.sampling.jitter_seed=-2"}); }),
            "preset levoy with --set overrides: reconstruction.sampling.jitter_seed: -2 (expected an integer >= 0)");
  EXPECT_NE(error_of([] { with({"reconstruction.sampling.pattern=CF", "reconstruction.sampling.jitter=0.5"}); })
                .find("reconstruction.sampling: unknown key \"jitter\""),
            std::string::npos);
  EXPECT_NE(error_of([] { with({"algorithm.engine=volpack", "reconstruction.sampling.jitter=0.5"}); })
                .find("reconstruction.sampling.jitter: 0.5 (expected 0 with algorithm.engine volpack"),
            std::string::npos);
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// The engines' rules on the spec alone are validation rules: `spec check` and `plan` refuse
// what a render would, naming the key, before anything is rendered.
TEST(SpecErrors, EngineRulesAreCheckedBeforeARender) {
  const std::string splat = "preset splatting with --set overrides: ";
  EXPECT_EQ(error_of([] { with({"optical_model=mip"}, "splatting"); }),
            splat + "optical_model: mip (expected emission_absorption, emission or absorption with algorithm.engine "
                    "splat: the object-order engine composites, it takes no maximum)");
  EXPECT_EQ(error_of([] { with({"image.supersampling=2"}, "coherent-projection"); }),
            "preset coherent-projection with --set overrides: image.supersampling: 2 (expected 1 with "
            "algorithm.engine splat: the object-order engine samples pixel centres)");
  EXPECT_EQ(error_of([] {
              with({"reconstruction.footprint.sheet_buffer=true", "color_lighting.opacity_correction.convention=none"},
                   "splatting");
            }),
            splat + "color_lighting.opacity_correction.convention: none (expected power or exponential with "
                    "reconstruction.footprint.sheet_buffer: sheet buffers add optical depths)");
  const std::string levoy = "preset levoy with --set overrides: ";
  EXPECT_EQ(error_of([] { with({"algorithm.engine=volpack"}); }),
            levoy + "classification.surface.type: ISO (expected none with algorithm.engine volpack: VolPack "
                    "classifies by value through one table)");
  EXPECT_EQ(error_of([] {
              with({"algorithm.engine=volpack", "classification.surface.type=none", "view.projection=perspective"});
            }),
            levoy + "view.projection: perspective (expected parallel with algorithm.engine volpack: the "
                    "shear-warp here renders parallel views)");
  EXPECT_EQ(error_of([] {
              with({"algorithm.engine=volpack", "classification.surface.type=none", "color_lighting.lighting=phong"});
            }),
            levoy + "color_lighting.lighting.model: phong (expected none with algorithm.engine volpack)");
  // What the engines render stays valid.
  for (const char* p : {"splatting", "coherent-projection", "levoy"}) EXPECT_EQ(error_of([p] { with({}, p); }), "(no error)");
  EXPECT_EQ(error_of([] { with({"algorithm.engine=volpack", "classification.surface.type=none"}); }), "(no error)");
}

}  // namespace
}  // namespace dvrdiff
