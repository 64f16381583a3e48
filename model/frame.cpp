#include "model/frame.hpp"

#include "base/error.hpp"

namespace dvrdiff {

const Image& BrickWindow::front_image(int width, int height) const {
  const Image* front = wait_for_front ? wait_for_front() : nullptr;
  if (!front || front->width() != width || front->height() != height)
    throw Error(ErrorKind::Internal, "bricks chained front to back: no front image of the spec's size " +
                                         std::to_string(width) + "x" + std::to_string(height));
  return *front;
}

void check_render_options(const RenderOptions& options) {
  if (options.threads < 0)
    throw Error(ErrorKind::Usage, "RenderOptions::threads: " + std::to_string(options.threads) + " (expected >= 0)");
  if (!(options.records_alpha > 0 && options.records_alpha <= 1))
    throw Error(ErrorKind::Usage, "RenderOptions::records_alpha: " + json_brief(Json(options.records_alpha)) +
                                      " (expected a number in (0, 1])");
  if (options.brick && (options.rows[0] != 0 || options.rows[1] != 0))
    throw Error(ErrorKind::Usage, "RenderOptions::rows: [" + std::to_string(options.rows[0]) + ", " +
                                      std::to_string(options.rows[1]) +
                                      ") (expected every row, [0, 0), in a brick-parallel render)");
  const int lanes = options.simd_lanes;
  if (lanes != 0 && lanes != 1 && lanes != 2 && lanes != 4)
    throw Error(ErrorKind::Usage, "RenderOptions::simd_lanes: " + std::to_string(lanes) +
                                      " (expected 0 for the widest, or 1, 2 or 4)");
}

std::array<int, 2> row_window(const RenderOptions& options, int height) {
  const auto [first, end] = options.rows;
  if (first == 0 && end == 0) return {0, height};
  auto aligned = [&](int y) { return y % kRowAlign == 0 || y == height; };
  if (!(first >= 0 && first < end && end <= height && aligned(first) && aligned(end)))
    throw Error(ErrorKind::Usage, "RenderOptions::rows: [" + std::to_string(first) + ", " + std::to_string(end) +
                                      ") (expected rows 0 <= first < end <= " + std::to_string(height) +
                                      ", each a multiple of " + std::to_string(kRowAlign) +
                                      " or the image height, or [0, 0) for every row)");
  return {first, end};
}

std::array<std::size_t, 2> row_window_tiles(const RenderOptions& options, int height, int tile, int tiles_x) {
  const auto [row0, row1] = row_window(options, height);
  return {std::size_t(row0 / tile) * std::size_t(tiles_x), std::size_t((row1 + tile - 1) / tile) * std::size_t(tiles_x)};
}

Json FrameStats::to_json() const {
  Json j = {{"render_ms", render_ms},
          {"setup_ms", setup_ms},
          {"embree_ms", embree_ms},
          {"threads", threads},
          {"rays", rays},
          {"rays_hit", rays_hit},
          {"samples", samples},
          {"samples_skipped", samples_skipped},
          {"intervals_composited", intervals_composited},
          {"gradient_evaluations", gradient_evaluations},
          {"voxels_classified", voxels_classified},
          {"early_terminations", early_terminations},
          {"records", records},
          {"macrocells", macrocells},
          {"macrocells_empty", macrocells_empty},
          {"empty_space_queries", empty_space_queries},
          {"items_skipped", items_skipped},
          {"tiles_terminated", tiles_terminated}};
  if (!kernel.empty()) j["kernel"] = kernel;
  return j;
}

}  // namespace dvrdiff
