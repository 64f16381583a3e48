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
  const int lanes = options.simd_lanes;
  if (lanes != 0 && lanes != 1 && lanes != 2 && lanes != 4)
    throw Error(ErrorKind::Usage, "RenderOptions::simd_lanes: " + std::to_string(lanes) +
                                      " (expected 0 for the widest, or 1, 2 or 4)");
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
