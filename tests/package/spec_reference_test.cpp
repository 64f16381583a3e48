// docs/spec-reference.md is `dvrdiff spec reference`'s output, and that reference agrees
// with the parser: every key the emitter writes is listed, every listed key parses in its
// context, every listed enum value is accepted, and every stated bound is the one
// validate() enforces (the bound itself accepted or rejected as stated, just outside it
// rejected).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "specs/spec_reference.hpp"
#include "tests/support/process.hpp"

namespace dvrdiff {
namespace {

const char* const kRegenerate =
    "regenerate it with: build/cli/dvrdiff spec reference > docs/spec-reference.md";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "a.b[0].c" from "a.b[].c": the key path error messages use.
std::string message_path(const std::string& path) {
  std::string out;
  for (char ch : path) out += ch == '[' ? std::string("[0") : std::string(1, ch);
  return out;
}

// The complete JSON of a key's context, which spec_from_json reads back unchanged.
Json full_context(const SpecKey& k) { return to_json(spec_from_json(k.context)); }

// The error spec_from_json gives for `j`, or "" when it parses.
std::string parse_error(const Json& j) {
  try {
    spec_from_json(j);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SpecReference, DocumentIsCurrent) {
  const std::string path = std::string(DVRDIFF_SOURCE_DIR) + "/docs/spec-reference.md";
  const std::string doc = read_file(path);
  const std::string generated = spec_reference_markdown();
  if (doc == generated) return;
  std::istringstream a(doc), b(generated);
  std::string la, lb;
  int line = 0;
  while (true) {
    ++line;
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) break;
    if (la != lb || more_a != more_b) break;
  }
  FAIL() << "docs/spec-reference.md is stale (first difference at line " << line
         << ");\n" << kRegenerate << "\n  in the file: " << la << "\n  generated:   " << lb;
}

TEST(SpecReference, CommandPrintsTheSameText) {
  const std::string cli = DVRDIFF_CLI_PATH;
  const auto md = test::run_command(cli + " spec reference");
  EXPECT_EQ(md.code, 0);
  EXPECT_EQ(md.out, spec_reference_markdown());
  const auto explicit_md = test::run_command(cli + " spec reference --format markdown");
  EXPECT_EQ(explicit_md.out, md.out);
  const auto json = test::run_command(cli + " spec reference --format json");
  ASSERT_EQ(json.code, 0);
  const Json keys = Json::parse(json.out);
  ASSERT_EQ(keys.size(), spec_keys().size());
  EXPECT_EQ(keys[0]["path"], spec_keys()[0].path);
  EXPECT_EQ(test::run_command(cli + " spec reference --format yaml 2>&1").code, 2);
}

TEST(SpecReference, EveryKeyParsesInItsContextAndHasItsDefault) {
  ASSERT_GT(spec_keys().size(), 100u);
  for (const SpecKey& k : spec_keys()) {
    SCOPED_TRACE(k.path + (k.when.empty() ? "" : " (" + k.when + ")"));
    Json full;
    ASSERT_NO_THROW(full = full_context(k));
    EXPECT_EQ(spec_from_json(full), spec_from_json(k.context));
    EXPECT_FALSE(k.meaning.empty());
    EXPECT_FALSE(k.default_text.empty());
    const auto ptr = spec_key_pointer(k.path);
    if (!k.required && full.contains(ptr)) {
      EXPECT_EQ(full.at(ptr), k.default_value);
    }
    if (k.required) {
      // Leaving a required key out is an error naming it (top-level required keys only:
      // an element's key is required within each element).
      if (k.path.find("[]") == std::string::npos) {
        Json without = full;
        without.at(ptr.parent_pointer()).erase(ptr.back());
        if (k.path == "scene.volume.file") continue;  // without it the volume is a generator
        EXPECT_NE(parse_error(without), "") << "parsed without " << k.path;
      }
    }
  }
}

// Every key to_json() writes, as reference paths ("scene.lights[].color").
void collect(const Json& j, const std::string& path, std::set<std::string>& out,
             bool element = false) {
  if (!path.empty() && !element) out.insert(path);
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      collect(*it, path.empty() ? it.key() : path + "." + it.key(), out);
  } else if (j.is_array() && !j.empty() && j[0].is_object()) {
    for (const auto& e : j) collect(e, path + "[]", out, true);
  }
}

TEST(SpecReference, EveryEmittedKeyIsListed) {
  std::set<std::string> listed;
  for (const SpecKey& k : spec_keys()) listed.insert(k.path);
  std::vector<Spec> specs = {default_spec()};
  for (const auto& info : preset_infos()) specs.push_back(preset_spec(info.name));
  for (const SpecKey& k : spec_keys()) specs.push_back(spec_from_json(k.context));
  std::set<std::string> emitted;
  for (const Spec& s : specs) collect(to_json(s), "", emitted);
  // Group objects themselves are headings, not keys.
  for (const char* group : {"scene", "view", "image", "reconstruction", "classification",
                            "gradient", "color_lighting", "algorithm",
                            "reconstruction.interpolation", "reconstruction.sampling",
                            "reconstruction.footprint", "classification.surface",
                            "color_lighting.opacity_correction"})
    emitted.erase(group);
  for (const std::string& path : emitted) EXPECT_TRUE(listed.count(path)) << path << " is not listed";
}

TEST(SpecReference, EveryEnumValueAndAliasIsAccepted) {
  for (const SpecKey& k : spec_keys()) {
    if (k.values.empty()) continue;
    const auto ptr = spec_key_pointer(k.path);
    for (const auto& v : k.values) {
      for (const std::string& spelling : {v.name, v.alias}) {
        if (spelling.empty()) continue;
        Json j = full_context(k);
        if (j.contains(ptr))
          j[ptr] = spelling;
        else  // "lighting": "none" holds its model as a string
          j[ptr.parent_pointer()] = Json{{ptr.back(), spelling}};
        const std::string error = parse_error(j);
        // Another item may not allow this value (a footprint on the ray caster), but the
        // value itself is known.
        EXPECT_EQ(error.find("unknown value"), std::string::npos) << k.path << " = " << spelling << ": " << error;
        EXPECT_EQ(error.find("unknown preset"), std::string::npos) << k.path << " = " << spelling << ": " << error;
      }
    }
  }
}

TEST(SpecReference, BoundsAreTheOnesValidateEnforces) {
  int checked = 0;
  for (const SpecKey& k : spec_keys()) {
    if (!k.min && !k.max) continue;
    SCOPED_TRACE(k.path);
    const bool integer = k.type == "integer";
    ASSERT_TRUE(integer || k.type == "number");
    const auto ptr = spec_key_pointer(k.path);
    auto error_at = [&](double v) {
      Json j = full_context(k);
      if (integer)
        j[ptr] = static_cast<long long>(v);
      else
        j[ptr] = v;
      return parse_error(j);
    };
    auto check = [&](const SpecBound& b, double outward) {
      const double inward = -outward;
      const double step = integer ? 1.0 : std::max(1e-6, std::fabs(b.value) * 1e-6);
      if (b.open) {
        EXPECT_NE(error_at(b.value), "") << b.value << " accepted, but the bound is open";
        EXPECT_EQ(error_at(b.value + inward * step), "") << "just inside " << b.value;
      } else {
        EXPECT_EQ(error_at(b.value), "") << "the closed bound " << b.value;
        const std::string e = error_at(b.value + outward * step);
        EXPECT_NE(e.find(message_path(k.path)), std::string::npos)
            << "just outside " << b.value << ": \"" << e << "\"";
      }
      ++checked;
    };
    if (k.min) check(*k.min, -1.0);
    if (k.max) check(*k.max, +1.0);
  }
  EXPECT_GT(checked, 40);
}

TEST(SpecReference, ValuesColumnStatesTypesAndRanges) {
  auto find = [](const std::string& path, const std::string& when = "") -> const SpecKey& {
    for (const SpecKey& k : spec_keys())
      if (k.path == path && (when.empty() || k.when == when)) return k;
    throw std::runtime_error("no key " + path);
  };
  EXPECT_EQ(spec_key_values(find("image.width")), "integer in [1, 16384]");
  EXPECT_EQ(spec_key_values(find("view.fov")), "number in (0, 180)");
  EXPECT_EQ(spec_key_values(find("reconstruction.termination")), "number in (0, 1]");
  EXPECT_EQ(spec_key_values(find("reconstruction.sampling.step")), "number > 0");
  EXPECT_EQ(spec_key_values(find("pipeline_order")), "`DATA` | `COLOR` | `COLOR_OW`");
  EXPECT_EQ(find("scene.volume.n", "generator ramp").default_text, "4");
  EXPECT_EQ(find("scene.volume.n", "generator marschner-lobb").default_text, "41");
  EXPECT_EQ(find("reconstruction.footprint.sigma").default_text, "0.7");
  EXPECT_EQ(find("color_lighting.lighting.model").default_text, "\"none\"");
  EXPECT_TRUE(find("scene.volume.dims").required);
}

}  // namespace
}  // namespace dvrdiff
