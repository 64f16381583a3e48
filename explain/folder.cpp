// An explanation as a folder of files (explain.hpp, write_folder).
#include <filesystem>

#include "base/atomic_file.hpp"
#include "specs/spec_json.hpp"
#include "explain/explain.hpp"
#include "io/png.hpp"

namespace dvrdiff::explain {
namespace {

std::array<float, 3> background_of(const std::string& spec_json) {
  const Spec s = spec_from_json(Json::parse(spec_json));
  return {float(s.scene.background[0]), float(s.scene.background[1]), float(s.scene.background[2])};
}

}  // namespace

void name_path_pictures(const ExplainResult& r, Json& j) {
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
    if (i > 0 && r.path[i].invalid.empty()) j["path"][i]["png"] = "path-" + std::to_string(i) + ".png";
  if (!r.path.empty()) {
    j["path"][0]["png"] = "A.png";
    j["path"][r.path.size() - 1]["png"] = "B.png";
  }
}

void write_folder(const ExplainResult& r, const Json& j, const std::string& text, const std::string& title,
                  const std::filesystem::path& dir) {
  io::write_png(r.image_a, r.background_a, dir / "A.png", r.spec_a_json);
  io::write_png(r.image_b, r.background_b, dir / "B.png", r.spec_b_json);
  for (std::size_t i = 1; i + 1 < r.path.size(); ++i) {
    const PathStep& step = r.path[i];
    if (!step.invalid.empty()) continue;
    io::write_png(step.image, background_of(step.spec_json), dir / ("path-" + std::to_string(i) + ".png"),
                  step.spec_json);
  }
  write_file_atomically(dir / "explain.json", json_dump(j, 2) + "\n");
  write_file_atomically(dir / "explain.txt", text);
  std::vector<std::string> pngs(r.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i)
    if (j.contains("path") && j["path"][i].contains("png")) pngs[i] = j["path"][i]["png"].get<std::string>();
  write_file_atomically(dir / "explain.html", format_html(r, title, pngs));
}

}  // namespace dvrdiff::explain
