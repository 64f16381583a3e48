// Brick-parallel rendering, sort-last (docs/scale-out.md): the volume is cut into bricks by a
// k-d split, each brick is rendered by the ray caster over its share of every ray
// (RenderOptions::brick) from its own grid points and ghost layers, and the shares are
// composited per pixel in visibility order, their sample records concatenated in the same
// order. workflow/bricks.hpp spreads the bricks over the ranks of a distributed run; here
// one process can render them all (what the tests compare with the whole render).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "model/frame.hpp"
#include "model/volume.hpp"
#include "specs/spec.hpp"

namespace dvrdiff::bricks {

// One brick: the positions it owns and the grid points it reads.
struct Brick {
  // Owned: whole-grid index coordinates x with lo[a] <= x[a] < hi[a] on every axis (grid
  // lines lo .. hi); a brick on a side of the grid also owns everything beyond that side.
  Dims lo{0, 0, 0}, hi{0, 0, 0};
  // The grid points it reads, [read_lo, read_hi) per axis: its own and the ghost layers the
  // filters, the gradients and the last interval of its share of a ray reach.
  Dims read_lo{0, 0, 0}, read_hi{0, 0, 0};
  std::uint64_t read_samples() const noexcept {
    return std::uint64_t(read_hi[0] - read_lo[0]) * std::uint64_t(read_hi[1] - read_lo[1]) *
           std::uint64_t(read_hi[2] - read_lo[2]);
  }
};

// A k-d split: every inner node cuts its box at a grid line of its longest axis (on a tie,
// the axis slowest in memory, z before y before x, so that bricks read in long runs), into
// parts that hold as many bricks as evenly as the count allows.
struct Split {
  struct Node {
    int axis = -1;          // -1: a leaf
    std::int64_t at = 0;    // the grid line it cuts at
    int low = -1, high = -1;  // children (nodes), below and above the cut
    int brick = -1;         // a leaf's brick
  };
  std::vector<Brick> bricks;  // in the tree's order, the low side first
  std::vector<Node> nodes;    // nodes[0] is the root
};

// The ghost layers a brick needs for `spec`, in grid points on every side: the
// reconstruction filter's radius, the gradient's reach (its filter's radius, or 2), twice the
// longest distance between two positions of a ray in voxels (the interval that leaves a
// brick ends in the next one) and 2 more.
int ghost_layers(const Spec& spec);

// Cuts a grid of `dims` into `count` >= 1 bricks with `ghost` ghost layers, every cut on
// `axis` when it is 0, 1 or 2 (slabs). Throws a Usage error when the grid has too few cells
// to give every brick one on the cut axes.
Split split(const Dims& dims, int count, int ghost, int axis = -1);

// The axis a brick-parallel render of `spec` cuts on (split()'s `axis`): for Gaussian
// splatting the principal axis of the view, whose sheets its splats are visited by, so that
// every brick holds whole sheets and each pixel meets the splats in the whole render's
// order; -1 (the longest axis of each node) otherwise.
int split_axis(const Spec& spec, const GridGeometry& whole);

// The bricks front to back for the spec's view (for a parallel view, by the view
// direction; for a perspective one, by the eye's side of each cut): a visibility order for
// every ray.
std::vector<int> visibility_order(const Split& split, const Spec& spec, const GridGeometry& whole);

// The window that renders `brick` of `whole`, whose finite values span `range`
// (RenderOptions::brick).
BrickWindow window(const Brick& brick, const GridGeometry& whole, ValueRange range);

// Renders one brick's share: `brick_volume` holds the grid points [read_lo, read_hi) of the
// whole grid, and `range` is the whole volume's value range. The share's image is its part
// of every pixel, associated RGBA composited from zero; its records (when asked for) are its
// records in order, their accumulated opacity counted from zero. Chained
// (`wait_for_front`, called once the brick is set up, gives the composite of the bricks in
// front: BrickWindow::wait_for_front), every ray starts from its pixel there and stops where
// the whole render stops: the image is then the composite so far and the records'
// opacities count from the front.
Frame render_share(const Spec& spec, const Volume& brick_volume, const Brick& brick, const GridGeometry& whole,
                   ValueRange range, const RenderOptions& options,
                   std::function<const Image*()> wait_for_front = {});

// A share as bytes (image, records when kept, counters) and back; unpack throws an Internal
// error for bytes that are not a share of a width x height image. A share whose image is
// 0 x 0 (its image composited over the ranks apart, by radix-k) comes back so.
std::string pack_share(const Frame& share);
Frame unpack_share(std::string_view bytes, int width, int height);

// Composites shares given front to back: each pixel's colour and opacity by the spec's
// optical model (over; emission adds colour), a pixel whose opacity has reached the early
// termination threshold taking nothing from the shares behind it; records concatenated,
// their accumulated opacities counted over the shares in front, and those that start past
// options.records_alpha left out. Counters add up (rays and rays_hit are the image's, those
// of the first share). Chained shares (render_share with `front`) are composited already:
// the frame's image is the last one's, the records are concatenated as they are.
Frame composite(const Spec& spec, std::vector<Frame> shares_front_to_back, const RenderOptions& options,
                bool chained = false);
// The image part of composite(): `count` pixels of each share (front to back) into `out`.
// A band of the image composites alone, the same bits as in the whole image (a distributed
// render composites each band on its own rank).
void composite_pixels(const Spec& spec, const RenderOptions& options, const std::vector<const Rgba*>& shares,
                      std::size_t count, Rgba* out);
// Radix-k compositing (Peterka et al. 2009) of the images of N ranks, each rank holding one
// share: rounds of radix k_1, k_2, ... with k_1 k_2 ... = N. A rank's digits are those of
// its visibility position p in mixed radix (p = d_1 + k_1 (d_2 + k_2 (d_3 + ...)), d_1
// fastest). In round i the ranks whose positions differ in digit i alone form a group of
// k_i: each cuts the part of the image it holds into k_i pieces of consecutive pixels, keeps
// piece d_i and sends piece j to the member with digit j, then composites the k_i pieces it
// has, in digit order (front to back: a group's members hold composites of consecutive runs
// of the visibility order, in order). After the last round each rank holds about 1/N of the
// image composited from every share. One round (k_1 = N) is direct send; rounds of 2 are
// binary swap. Per rank, the rounds send and receive (N - 1) / N of the image in all, in
// sum(k_i - 1) messages.
//
// The rounds for `ranks` with radix at most `radix` (>= 2) where the count allows: the
// largest factor <= radix first, a prime factor above it as a round of its own; none for 1.
std::vector<int> radix_rounds(int ranks, int radix);
// Position p's digit in round i, and the position of the member of its group with digit d.
int radix_digit(const std::vector<int>& rounds, int position, std::size_t round);
int radix_member(const std::vector<int>& rounds, int position, std::size_t round, int digit);
// The pixels [first, first + count) (of `pixels`, row-major) that position p holds after the
// first `done` rounds; piece j of a part [f, f + c) cut in k is [f + c j / k, f + c (j + 1) / k).
std::pair<std::size_t, std::size_t> radix_part(const std::vector<int>& rounds, int position, std::size_t done,
                                               std::size_t pixels);
// Radix-k in this process: the images given front to back (one per rank, in visibility
// order) composited round by round as ranks do it (workflow/bricks.hpp), then put together
// from every position's final part. With one round, composite_pixels() over all of them.
Image composite_radix(const Spec& spec, const RenderOptions& options, const std::vector<const Image*>& front_to_back,
                      const std::vector<int>& rounds);

// The shares' counters added up (rays and rays_hit: the first share's; times: the longest).
FrameStats combine_stats(const std::vector<Frame>& shares);

// Throws a Spec error for what independent bricks cannot split: 8-bit opacity precision
// (rounded after every step of a ray, so it depends on every step before). Chained bricks
// render it exactly.
void check_independent(const Spec& spec);

// Splits `whole` into `count` bricks and renders them one after the other in this process,
// then composites them: the render a distributed run of `count` ranks gives (chained: each
// brick started from the composite of those in front, as `render --brick-termination
// across` does it).
Frame render_bricks(const Spec& spec, const Volume& whole, int count, const RenderOptions& options,
                    bool chained = false);

}  // namespace dvrdiff::bricks
