// Pre-integrated classification (Engel, Kraus & Ertl, "High-quality pre-integrated volume
// rendering using hardware-accelerated pixel shading", Graphics Hardware 2001): the scalar is
// taken as linear between an interval's two end samples, and the piecewise-linear transfer
// function is integrated along it. We do not tabulate (s_f, s_b, d) as the paper does: each
// interval is split at the transfer function's breakpoints and integrated directly, so the
// result is the exact reference for piecewise-linear data along a segment (formulas:
// docs/render.md, "PREINT").
#pragma once

#include <vector>

#include "pipeline/classify.hpp"
#include "pipeline/composite.hpp"
#include "specs/spec.hpp"

namespace dvrdiff {

class PreIntegrator {
 public:
  // The spec's transfer function (opacity and colour points), its colour domain and its
  // opacity correction, which defines the extinction: tau(s) = -log(1 - alpha(s)) / u
  // (power) or alpha(s) / u (exponential), u = correction_unit * unit_length.
  PreIntegrator(const Spec& spec, double unit_length);

  // The associated contribution of an interval of `length` whose scalar runs linearly from
  // `front` to `back`. alpha_raw is the transfer function's opacity at `front`.
  // Accurate to about 1e-12 (Gauss-Legendre on pieces of optical depth <= 1); see the .cpp.
  Contribution operator()(double front, double back, double length) const noexcept;

  // Optical depth of the extinction over a piece where the opacity runs linearly from a0 to
  // a1 along `length` (exact; public for tests).
  double optical_depth(double a0, double a1, double length) const noexcept;

 private:
  struct Piece;
  void integrate_piece(const Piece& p, double& depth, double rgb[3]) const noexcept;

  std::vector<double> breaks_;  // every abscissa of the opacity and colour points, sorted, unique
  PiecewiseLinear opacity_, red_, green_, blue_;
  bool power_ = true;           // power (else exponential) correction
  bool associated_ = false;     // the colours are associated (AS transfer function)
  double inverse_unit_ = 1.0;   // 1 / u
};

}  // namespace dvrdiff
