// The Plan: decided once per frame from the spec, what a rendering really needs to
// compute. No gradients unless shading or surface classification reads them; no records
// unless asked; empty-space bounds when the classification can be transparent; early
// termination when the compositing order and optical model allow it. Frame stats prove it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/frame.hpp"
#include "model/volume.hpp"
#include "specs/spec.hpp"

namespace dvrdiff {

// The decisions; every field follows from the spec and the options (see make_plan).
struct Plan {
  Engine engine = Engine::Raycast;
  bool shading = false;               // Phong lighting
  bool gradient_magnitude = false;    // the classification reads |grad f|
  bool gradients = false;             // any gradient at all
  bool gradients_at_samples = false;  // DATA: at each sample point
  bool gradients_at_voxels = false;   // COLOR, COLOR_OW: once per grid point
  bool voxel_classification = false;  // COLOR, COLOR_OW: classify grid points once per frame
  bool records = false;               // RenderOptions::records
  double records_alpha = 1.0;         // RenderOptions::records_alpha
  std::vector<float> records_until;   // RenderOptions::records_until (empty: none)
  bool empty_space = false;           // build and query the empty-space bounds
  bool empty_space_needs_zero_color = false;  // colour counts even where opacity is 0
  // Stop a ray at `termination` accumulated opacity: only when it is < 1, compositing is
  // front to back and the optical model is emission-absorption or absorption.
  bool early_termination = false;
  double termination = 1.0;           // reconstruction.termination
  std::string empty_space_reason;     // why not, when empty_space is false
  std::string empty_space_note;       // a condition on the volume not known yet, or empty

  // The plan in words, one decision a line, each with its reason ("gradients: none (no
  // lighting and no gradient-dependent classification)"): what `dvrdiff plan` prints.
  std::vector<std::string> describe() const;
};

// Decides the plan of rendering `spec` (assumed valid) with `options`. Cheap (no volume is
// read); both engines call it once per frame with their volume's `grid`. Without one, the
// grid is the spec's when it says (a generator's grid is regular, reconstruction.geometry R
// asks for one); otherwise a decision that depends on it says so in `empty_space_note`.
Plan make_plan(const Spec& spec, const RenderOptions& options,
               std::optional<GridKind> grid = std::nullopt);

}  // namespace dvrdiff
