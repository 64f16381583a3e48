#include "pipeline/plan.hpp"

#include <sstream>

#include "pipeline/classify.hpp"

namespace dvrdiff {

Plan make_plan(const Spec& spec, const RenderOptions& options, std::optional<GridKind> grid) {
  check_render_options(options);
  Plan p;
  p.engine = spec.algorithm.engine;
  const Classifier classifier(spec);
  p.shading = spec.color_lighting.lighting.model == LightingModel::Phong;
  p.gradient_magnitude = classifier.needs_gradient_magnitude();
  p.gradients = p.shading || p.gradient_magnitude;
  p.voxel_classification = spec.pipeline_order != PipelineOrder::Data;
  p.gradients_at_samples = p.gradients && !p.voxel_classification;
  p.gradients_at_voxels = p.gradients && p.voxel_classification;
  p.records = options.records;
  p.records_alpha = options.records_alpha;
  if (options.records && options.records_alpha < 1 && !options.records_until.empty()) {
    const std::size_t pixels = std::size_t(spec.image.width) * std::size_t(spec.image.height);
    if (options.records_until.size() != pixels)
      throw Error(ErrorKind::Usage, "RenderOptions::records_until has " + std::to_string(options.records_until.size()) +
                                        " values (expected one per pixel: " + std::to_string(pixels) + ")");
    p.records_until = options.records_until;
  }
  const ColorLightingSpec& c = spec.color_lighting;
  const OpticalModel model = spec.optical_model;
  // Where the colour counts without opacity, empty space must also be colourless.
  p.empty_space_needs_zero_color =
      classifier.output_associated() ||
      (c.integration != ColorIntegration::Integrated && c.integration != ColorIntegration::PreIntegrated &&
       c.equation == CompositingEquation::Associated);
  if (!spec.algorithm.empty_space_bounds) {
    p.empty_space_reason = "turned off by algorithm.empty_space_bounds";
  } else if (p.engine == Engine::Splat) {
    p.empty_space_reason = "the splat engine skips empty macrocells, voxels and cells itself";
  } else if (p.engine == Engine::Volpack) {
    p.empty_space_reason = "VolPack skips transparent voxels with its own run-length encoding";
  } else if (model == OpticalModel::Mip) {
    p.empty_space_reason = "MIP looks at every sample, transparent or not";
  } else {
    p.empty_space = true;
  }
  if (!grid && (spec.scene.volume.source == VolumeSource::Generator ||
                spec.reconstruction.geometry == GeometryRule::Regular))
    grid = GridKind::Regular;
  if (p.empty_space && grid == GridKind::Rectilinear) {
    p.empty_space = false;
    p.empty_space_reason = "rectilinear grids are not mapped into the Embree scene yet";
  } else if (p.empty_space && !grid) {
    p.empty_space_note = "if the volume file's grid is regular: a rectilinear grid turns them off";
  }
  p.termination = spec.reconstruction.termination;
  p.early_termination = p.termination < 1.0 &&
                        c.direction == CompositingDirection::FrontToBack &&
                        (model == OpticalModel::EmissionAbsorption || model == OpticalModel::Absorption);
  return p;
}

std::vector<std::string> Plan::describe() const {
  std::vector<std::string> lines;
  auto yes_no = [](bool b) { return b ? "yes" : "no"; };
  std::string engine_line = "engine: ";
  engine_line += enum_name<Engine>(kEngines, engine);
  lines.push_back(engine_line);
  if (!gradients)
    lines.push_back("gradients: none (no lighting and no gradient-dependent classification)");
  else
    lines.push_back(std::string("gradients: ") +
                    (gradients_at_voxels ? "at grid points, once per frame" : "at every sample") +
                    " (for " + (shading ? "Phong shading" : "") +
                    (shading && gradient_magnitude ? " and " : "") +
                    (gradient_magnitude ? "the classification's |grad f|" : "") + ")");
  lines.push_back(std::string("classification: ") +
                  (voxel_classification ? "at grid points once per frame, colours interpolated"
                                        : "at every sample, after interpolating the data"));
  lines.push_back(std::string("shading: ") + yes_no(shading));
  if (records) {
    std::ostringstream s;
    s << "sample records: kept";
    if (records_alpha < 1.0) s << " until a pixel's opacity reaches " << records_alpha;
    if (!records_until.empty()) s << " (or, past it, a depth given per pixel)";
    lines.push_back(s.str());
  } else {
    lines.push_back("sample records: not kept (nothing asked for them)");
  }
  lines.push_back(empty_space ? std::string("empty-space bounds: yes (macrocells in an Embree scene") +
                                    (empty_space_needs_zero_color ? "; colourless and transparent" : "") +
                                    (empty_space_note.empty() ? "" : "; " + empty_space_note) + ")"
                              : "empty-space bounds: no (" + empty_space_reason + ")");
  if (early_termination) {
    std::ostringstream s;
    s << "early termination: at accumulated opacity " << termination;
    lines.push_back(s.str());
  } else {
    lines.push_back(termination < 1.0 ? "early termination: no (the compositing order or optical "
                                        "model does not allow it)"
                                      : "early termination: no (termination threshold is 1)");
  }
  return lines;
}

}  // namespace dvrdiff
