// VolPack's shear-warp renderer (Lacroute, Stanford) driven from a spec: the spec's volume,
// opacity and colour transfer functions, parallel view, image size and termination
// threshold, rendered with vpRenderRawVolume (classification during rendering) or
// vpClassifyVolume + vpRenderClassifiedVolume (run-length encoded, classified once), so its
// image and time sit beside ours in one run. Built only when Debian's libvolpack1-dev is
// installed (then DVRDIFF_HAVE_VOLPACK is defined for its users). docs/volpack.md says how the spec maps onto
// VolPack's model and what cannot be matched.
#pragma once

#include "model/frame.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff::volpack {

enum class Mode {
  Raw,         // vpRenderRawVolume: classifies every voxel it reaches, in every frame
  Classified,  // vpClassifyVolume once (setup_ms), then vpRenderClassifiedVolume (render_ms)
};

// Renders `volume` under `spec` with VolPack. The image is VolPack's 8-bit RGBA divided by
// 255 (associated colour, rows top to bottom). stats.render_ms is the render call alone;
// stats.setup_ms the voxel copy (and, for Classified, the classification and run-length
// encoding), not part of render_ms. Throws a Spec error for what VolPack cannot render:
// perspective views, surface classification, lighting, non-integer or out-of-range data
// (VolPack classifies 8-bit values 0..255 here), and an InputOrData error for VolPack's own
// failures, with its message.
Frame render(const Spec& spec, const Volume& volume, Mode mode);

}  // namespace dvrdiff::volpack
