// Bad specs, as the user meets them: `dvrdiff spec check FILE` (and render, plan, spec show,
// which read specs the same way) exit 2 with one line naming the file, the key path, the
// value and what was expected. Rows of docs/robustness.md.
#include <gtest/gtest.h>

#include "tests/robustness/robustness_util.hpp"

namespace dvrdiff::robustness {
namespace {

struct Case {
  const char* row;
  std::string json;     // the spec file
  std::string message;  // stderr after "dvrdiff spec check: FILE: "
  bool prefix = false;
  int code = 2;
};

void run_cases(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    Scratch s;
    const std::string f = s.in("spec.json");
    write_file(f, c.json);
    const CliResult r = dvrdiff_cli(s, "spec check " + quoted(f));
    EXPECT_EQ(r.code, c.code) << c.row << "\n" << r.err;
    const std::string expected = "dvrdiff spec check: " + f + ": " + c.message;
    if (c.prefix)
      EXPECT_EQ(r.err.substr(0, expected.size()), expected) << c.row << "\n" << r.err;
    else
      EXPECT_EQ(r.err, expected + "\n") << c.row;
    // render refuses the same spec before rendering anything.
    const CliResult render = dvrdiff_cli(s, "render " + quoted(f) + " -o " + quoted(s.out("x.exr")));
    EXPECT_EQ(render.code, c.code) << c.row;
    EXPECT_TRUE(s.left_in_out().empty()) << c.row;
  }
}

TEST(SpecInput, UnknownKeys) {
  run_cases({
      {"unknown key (a typo)", R"({"image": {"heigth": 8}})",
       "image: unknown key \"heigth\"; did you mean \"height\"? expected one of height, "
       "supersampling, width"},
      {"unknown key (two letters swapped in a short key)", R"({"image": {"widht": 8}})",
       "image: unknown key \"widht\"; did you mean \"width\"? expected one of height, "
       "supersampling, width"},
      {"unknown key (nothing close)", R"({"image": {"depth": 8}})",
       "image: unknown key \"depth\" expected one of height, supersampling, width"},
      {"unknown group", R"({"colour_lighting": {}})",
       "spec: unknown key \"colour_lighting\"; did you mean \"color_lighting\"? expected one of ",
       true},
      {"a key of another variant", R"({"reconstruction": {"sampling": {"pattern": "CF", "step": 0.5}}})",
       "reconstruction.sampling: unknown key \"step\" expected one of faces, pattern"},
  });
}

TEST(SpecInput, WrongTypes) {
  run_cases({
      {"string for an integer", R"({"image": {"width": "wide"}})",
       "image.width: \"wide\" (expected an integer)"},
      {"fraction for an integer", R"({"image": {"width": 8.5}})",
       "image.width: 8.5 (expected an integer)"},
      {"short vector", R"({"view": {"eye": [1, 2]}})",
       "view.eye: [1,2] (expected an array of 3 numbers)"},
      {"string for a boolean", R"({"algorithm": {"empty_space_bounds": "yes"}})",
       "algorithm.empty_space_bounds: \"yes\" (expected true or false)"},
      {"object for an array", R"({"scene": {"lights": {}}})",
       "scene.lights: {} (expected an array of lights)"},
      {"number for a group", R"({"view": 3})", "view: 3 (expected an object)"},
      {"a spec that is not an object", "[1, 2]", "spec: [1,2] (expected a JSON object)"},
      {"unknown enum value", R"({"reconstruction": {"sampling": {"pattern": "REGULAR"}}})",
       "reconstruction.sampling.pattern: unknown value \"REGULAR\"", true},
  });
}

TEST(SpecInput, OutOfRangeValues) {
  run_cases({
      {"termination above 1", R"({"reconstruction": {"termination": 1.5}})",
       "reconstruction.termination: 1.5 (expected an opacity in (0, 1]; 1 = none)"},
      {"termination 0", R"({"reconstruction": {"termination": 0}})",
       "reconstruction.termination: 0 (expected an opacity in (0, 1]; 1 = none)"},
      {"opacity above 1", R"({"classification": {"opacity": [[0, 0], [255, 1.2]]}})",
       "classification.opacity[1][1]: 1.2 (expected a number in [0, 1])"},
      {"transfer function out of order", R"({"classification": {"opacity": [[255, 0], [0, 1]]}})",
       "classification.opacity[1][0]: 0 (expected values in nondecreasing order (previous is 255))"},
      {"binary range reversed", R"({"classification": {"surface": {"type": "BIN", "range": [200, 100]}}})",
       "classification.surface.range: [200, 100] (expected [low, high] with low <= high)"},
      {"iso thickness 0", R"({"classification": {"surface": {"type": "ISO", "contours": [{"value": 100, "thickness": 0}]}}})",
       "classification.surface.contours[0].thickness: 0 (expected a finite number > 0)"},
      {"image too wide", R"({"image": {"width": 20000}})",
       "image.width: 20000 (expected an integer in [1, 16384])"},
      {"negative step", R"({"reconstruction": {"sampling": {"step": -1}}})",
       "reconstruction.sampling.step: -1 (expected a finite number > 0)"},
      {"field of view 180", R"({"view": {"projection": "perspective", "fov": 180}})",
       "view.fov: 180 (expected degrees in (0, 180))"},
      {"negative splat radius", R"({"algorithm": {"preset": "splatting"}, "reconstruction": {"footprint": {"radius": -1}}})",
       "reconstruction.footprint.radius: -1 (expected a finite number > 0)"},
      {"negative volume spacing", R"({"scene": {"volume": {"file": "v.nrrd", "spacing": [1, -1, 1]}}})",
       "scene.volume.spacing[1]: -1 (expected a finite number > 0)"},
      {"zero raw dims", R"({"scene": {"volume": {"file": "v.raw", "dims": [4, 0, 4]}}})",
       "scene.volume.dims[1]: 0 (expected an integer >= 1 (a raw file needs its dims))"},
  });
}

TEST(SpecInput, ContradictoryItems) {
  run_cases({
      {"a footprint for the ray caster", R"({"reconstruction": {"footprint": {"profile": "GAUSSIAN"}}})",
       "reconstruction.footprint.profile: GAUSSIAN (expected NONE with algorithm.engine raycast: "
       "footprints belong to the splat engine)"},
      {"a sampling pattern for the splat engine", R"({"algorithm": {"engine": "splat"}})",
       "reconstruction.sampling.pattern: REG (expected NONE with algorithm.engine splat: "
       "object-order engines have no sampling pattern)"},
      {"early termination back to front",
       R"({"color_lighting": {"direction": "BF"}, "reconstruction": {"termination": 0.5}})",
       "reconstruction.termination: 0.5 (expected 1 with color_lighting.direction BF: "
       "back-to-front compositing cannot stop early)"},
      {"MIP with averaging", R"({"optical_model": "mip", "color_lighting": {"composite_color": "AVERAGING"}})",
       "color_lighting.composite_color: AVERAGING (expected SINGLE with optical_model mip: a "
       "maximum is taken over samples, not intervals)"},
      {"Gaussian splats of cells", R"({"algorithm": {"preset": "splatting"}, "reconstruction": {"data_location": "CELL"}})",
       "reconstruction.data_location: CELL (expected VOXEL with a GAUSSIAN footprint: Gaussian "
       "splats model voxels)"},
      {"look_at at the eye", R"({"view": {"eye": [1, 1, 1], "look_at": [1, 1, 1]}})",
       "view.look_at: the eye position (expected a point other than view.eye)"},
      {"look_at a rounding error from the eye", R"({"view": {"eye": [1, 1, 1], "look_at": [1, 1, 1.0000000000000002]}})",
       "view.look_at: 2.220446049250313e-16 from view.eye (expected a point at least 1e-9 of their magnitude "
       "(1.7320508075688774e-09) and 1e-150 away)"},
      {"look_at 1e-200 from an eye at the origin", R"({"view": {"eye": [0, 0, 0], "look_at": [0, 0, 1e-200]}})",
       "view.look_at: 1e-200 from view.eye (expected a point at least 1e-9 of their magnitude (0) and "
       "1e-150 away)"},
      {"a parallel extent of a denormal", R"({"view": {"parallel_extent": 1e-320}})",
       "view.parallel_extent: 1e-320 (expected at least 2.5980762113533163e-09: 1e-9 of the larger of "
       "|view.eye|, |view.look_at| and 1, the volume's size in bbox units, and 1e-150)"},
      {"a parallel extent below the world scale", R"({"view": {"units": "world", "eye": [0, 0, 1000], "look_at": [0, 0, 0], "parallel_extent": 1e-7}})",
       "view.parallel_extent: 1e-07 (expected at least 1.0000000000000002e-06: 1e-9 of the larger of |view.eye|, |view.look_at|, and 1e-150)"},
      {"supersampling past the ray limit", R"({"image": {"width": 16384, "height": 16384, "supersampling": 16}})",
       "image.supersampling: 16 at 16384x16384 (68719476736 rays) (expected at most 268435456 rays per frame "
       "(16384x16384): a smaller image or supersampling)"},
      {"up along the view direction", R"({"view": {"up": [0, 0, 1]}})",
       "view.up: a vector parallel to the view direction (expected a vector not parallel to it)"},
      {"one region boundary",
       R"({"classification": {"surface": {"type": "RB", "boundaries": [{"value": 1, "opacity": 1}]}}})",
       "classification.surface.boundaries: 1 boundaries (expected at least 2 {value, opacity, color} entries)"},
      {"a volume that is a generator and a file",
       R"({"scene": {"volume": {"generator": "ramp", "file": "v.nrrd"}}})",
       "scene.volume: give exactly one of \"generator\" or \"file\""},
      {"unknown preset", R"({"algorithm": {"preset": "splating"}})",
       "algorithm.preset: unknown preset \"splating\"; did you mean \"splatting\"? expected "
       "levoy, coherent-projection, splatting, shear-warp, voltx, opacity-weighting"},
  });
}

TEST(SpecInput, MalformedJson) {
  run_cases({
      {"invalid JSON", "{\"image\": {\"width\": 8,}\n}",
       "line 1, column 23: invalid JSON: syntax error while parsing object key - unexpected '}'; "
       "expected string literal"},
      {"empty spec file", "",
       "line 1, column 1: invalid JSON: syntax error while parsing value - unexpected end of "
       "input; expected '[', '{', or a literal"},
      {"JSON cut short", "{\"image\": {\"width\": 8", "line 1, column 22: invalid JSON: ", true},
  });
}

TEST(SpecInput, DuplicateKeysAreAnError) {
  run_cases({{"a key given twice", R"({"image": {"width": 8, "width": 16}})",
              "invalid JSON: key \"width\" given twice in one object"}});
}

// A spec file that is a folder reads as an empty file.
TEST(SpecInput, SpecFileThatIsAFolder) {
  Scratch s;
  fs::create_directories(s.in("spec.json"));
  const CliResult r = dvrdiff_cli(s, "spec check " + quoted(s.in("spec.json")));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "dvrdiff spec check: " + s.in("spec.json") +
                       ": line 1, column 1: invalid JSON: syntax error while parsing value - "
                       "unexpected end of input; expected '[', '{', or a literal\n");
}

TEST(SpecInput, NumberOutOfDoubleRange) {
  run_cases({{"a number out of double range", R"({"reconstruction": {"termination": 1e400}})",
              "line 1, column ", true}});
}

TEST(SpecInput, SetValueThatIsNotUtf8) {
  Scratch s;
  const CliResult r = dvrdiff_cli(s, "spec check levoy --set " + quoted("image.width=\xff"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("dvrdiff spec check: preset levoy with --set overrides: image.width: ", 0), 0u)
      << r.err;
}

TEST(SpecInput, VolumeFileNameThatIsNotUtf8) {
  Scratch s;
  const std::string name = s.in("caf\xe9.nrrd");
  const CliResult made = dvrdiff_cli(s, "data checkerboard -o " + quoted(name));
  ASSERT_EQ(made.code, 0) << made.err;
  const CliResult r = dvrdiff_cli(s, "render levoy --set image.width=8 --set image.height=8 --set " +
                                         quoted("scene.volume.file=" + name) + " -o " + quoted(s.out("x.exr")));
  EXPECT_EQ(r.code, 0) << r.err;
}

// A spec nested 100000 deep (200 KB) overflows the stack: nlohmann's copies and dumps recurse.
TEST(SpecInput, DeeplyNestedJson) {
  Scratch s;
  const std::size_t depth = 100000;
  write_file(s.in("deep.json"), "{\"scene\": " + std::string(depth, '[') + std::string(depth, ']') + "}");
  const CliResult r = dvrdiff_cli(s, "spec check " + quoted(s.in("deep.json")));
  EXPECT_EQ(r.code, 2) << r.err;
}

}  // namespace
}  // namespace dvrdiff::robustness
