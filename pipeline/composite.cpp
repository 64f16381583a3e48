#include "pipeline/composite.hpp"

namespace dvrdiff {

IntervalRule IntervalRule::from(const Spec& spec, bool colors_associated, double unit_length) {
  const ColorLightingSpec& c = spec.color_lighting;
  IntervalRule rule;
  rule.integration = c.integration;
  rule.averaging = c.composite_color == CompositeColor::Averaging;
  rule.correction = c.opacity_correction;
  rule.unit = c.correction_unit * unit_length;
  rule.constant = c.constant;
  rule.colors_associated = colors_associated;
  rule.equation_associated = c.equation == CompositingEquation::Associated;
  return rule;
}

}  // namespace dvrdiff
