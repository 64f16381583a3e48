// What a renderer returns: the image, the sample records when asked, and the frame stats
// whose counters show what was (and was not) computed.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "model/image.hpp"
#include "base/json_reader.hpp"
#include "model/sample_records.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

// One brick's share of a brick-parallel render (render/bricks.hpp): the volume handed to the
// engine is a brick of a larger one, ghost layers included, placed in the same world space.
// Rays and sample positions are placed over the whole grid, exactly as a render of the whole
// volume places them, and only the positions inside the owned box are composited (with
// intervals, also the interval that leaves the box), so that the bricks' shares partition
// the whole render's samples.
struct BrickWindow {
  GridGeometry whole;                     // the whole volume's grid
  std::array<std::int64_t, 3> offset{};   // whole-grid index of the brick's sample (0, 0, 0)
  // The owned world box: positions p with lo[a] <= p[a] < hi[a] on every axis (-inf and
  // +inf on the whole grid's sides, so that every position has one owner).
  std::array<double, 3> lo{-INFINITY, -INFINITY, -INFINITY}, hi{INFINITY, INFINITY, INFINITY};
  // The same box in whole-grid lines, for the object-order engines: the brick owns the
  // cells between lines owned_lo and owned_hi (coherent projection) and the grid points
  // x with owned_lo <= x < owned_hi, and on the grid's high side x <= owned_hi too
  // (Gaussian splatting's voxels).
  std::array<std::int64_t, 3> owned_lo{0, 0, 0}, owned_hi{0, 0, 0};
  ValueRange range;  // the whole volume's (shading's gradient floor follows it)
  // Chained front to back (optional): called once the brick is set up (its grid points
  // classified, its empty-space scene built), it returns the composite of the bricks in
  // front of this one, image-sized, associated RGBA, waiting for it if need be (a
  // distributed render receives it from the rank in front meanwhile). Each ray then starts
  // from its pixel's value and stops where the whole render stops (early termination over
  // all bricks); the share's image is the composite of this brick and those in front, and
  // its records count opacity from there.
  std::function<const Image*()> wait_for_front;
  // wait_for_front(), checked: throws an Internal error unless it gives a width x height
  // image (the spec's). Every engine that chains bricks takes its front through this.
  const Image& front_image(int width, int height) const;
};

// How to render (not what: that is the Spec). None of these change the image: the same
// spec gives bit-identical output for any thread count.
struct RenderOptions {
  int threads = 0;              // worker threads, >= 0; 0: all hardware threads
  bool records = false;         // keep sample records (Frame::records)
  // In (0, 1]: stop recording a pixel once its accumulated opacity reaches this (the
  // record that reaches it is kept); 1 records every contribution.
  double records_alpha = 1.0;
  // Per pixel (row-major, image.width * image.height values; empty: none; only with
  // records_alpha < 1): how deep a comparison needs the pixel's records, in the records'
  // depth units. Past records_alpha a pixel then also keeps every record that starts before
  // the deeper of this depth and the deepest end of its records up to records_alpha. -inf:
  // the pixel's records stop at records_alpha as without records_until (no window is needed
  // there); the lowest finite float: its own records' window only. That is what Corr's
  // window (down to where the later of two renderings reaches an opacity) needs of both, in
  // one render each (dvrdiff compare); Frame::records_complete_to says what was kept.
  std::vector<float> records_until;
  // The memory the records may take, in bytes (RecordBudget): a frame whose records would
  // need more stops with an Input error as soon as they pass it. 0: no limit.
  std::uint64_t max_record_bytes = 0;
  // SIMD lanes of the kernels that have them (Gaussian splatting, composite every splat):
  // 0 the widest this CPU runs well, or 1, 2 or 4 (4 with AVX2 where the CPU has it). The
  // output is the same bits for every choice; FrameStats::kernel names the one that ran.
  int simd_lanes = 0;
  // Called after each finished tile with (tiles done, tiles in all), from worker threads,
  // so it must be thread-safe and quick; may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  // Render one brick's share (BrickWindow); null: the volume is the whole. The ray caster,
  // coherent projection and Gaussian splatting render a brick; render/bricks.hpp composites
  // the shares.
  const BrickWindow* brick = nullptr;
  // Render only the image rows [rows[0], rows[1]); {0, 0}: every row. Each end is a
  // multiple of kRowAlign or the image height. The other rows are left transparent black
  // without records; the rows rendered (pixels, records, records_complete_to and
  // records_prefix) are the same bits as in the whole frame, so a frame rendered band by
  // band is the whole frame. The counters count what was rendered. dvrdiff compare renders
  // an object-order input band by band so that its records are never held whole at once.
  std::array<int, 2> rows{0, 0};
};

// The row windows' alignment (RenderOptions::rows): a multiple of every engine's tile.
inline constexpr int kRowAlign = 16;

// The rows [first, end) that `options` asks of an image `height` rows high: every row for
// {0, 0}. Throws a Usage error naming RenderOptions::rows unless 0 <= first < end <= height
// with each end a multiple of kRowAlign or height.
std::array<int, 2> row_window(const RenderOptions& options, int height);
// The tiles of row_window(options, height) in an engine's grid of `tile`-pixel square tiles
// numbered row-major, `tiles_x` to a row: [first, end). `tile` divides kRowAlign.
std::array<std::size_t, 2> row_window_tiles(const RenderOptions& options, int height, int tile, int tiles_x);

// Throws a Usage error naming the field when `options` cannot be honoured: threads < 0, or
// records_alpha outside (0, 1]. Every engine checks its options so before rendering.
void check_render_options(const RenderOptions& options);

// What one render computed. Counters are exact and deterministic; times are wall clock.
// The counters prove the Plan: gradient_evaluations is 0 when nothing needs gradients.
struct FrameStats {
  double render_ms = 0;        // the render alone: no loading, no writing
  double setup_ms = 0;         // classification tables, empty-space scene (part of render_ms)
  double embree_ms = 0;        // building the Embree scene (part of setup_ms)
  int threads = 1;             // worker threads used
  // The per-sample loop the frame ran: "general" (the reference loop), or the typed loop's
  // stages, e.g. "lattice/voxels_u8/point_nas/fb_float32" (raycast/trace_stages_impl.hpp); empty
  // for engines without such a choice.
  std::string kernel;
  std::uint64_t rays = 0;      // primary rays (image-order engine; supersampled rays count)
  std::uint64_t rays_hit = 0;            // rays that met the volume's domain
  std::uint64_t samples = 0;             // sample points reconstructed and classified
  std::uint64_t samples_skipped = 0;     // intervals in empty space, never evaluated
  std::uint64_t intervals_composited = 0;
  std::uint64_t gradient_evaluations = 0;
  std::uint64_t voxels_classified = 0;   // COLOR pipelines: grid points classified per frame
  std::uint64_t early_terminations = 0;  // rays stopped by reconstruction.termination
  std::uint64_t records = 0;             // sample records kept
  std::uint64_t macrocells = 0;          // macrocells of the empty-space bounds (splat engine: of voxels or cells)
  std::uint64_t macrocells_empty = 0;    // of which empty for this classification
  std::uint64_t empty_space_queries = 0;  // Embree queries for non-empty intervals
  // The object-order engine: voxels (Gaussian splatting) or cells (coherent projection)
  // never projected because they add nothing for this frame's classification, found per
  // macrocell or one by one (docs/splat.md); and the 16 x 16 tiles all of whose pixels
  // passed reconstruction.termination (from then on they take no splats or cells).
  std::uint64_t items_skipped = 0;
  std::uint64_t tiles_terminated = 0;

  // Adds o's per-ray and per-sample counters (rays ... empty_space_queries, except the
  // per-frame voxels_classified, macrocells and macrocells_empty) to these: merging the
  // stats of tiles.
  void add_counters(const FrameStats& o) noexcept {
    rays += o.rays;
    rays_hit += o.rays_hit;
    samples += o.samples;
    samples_skipped += o.samples_skipped;
    intervals_composited += o.intervals_composited;
    gradient_evaluations += o.gradient_evaluations;
    early_terminations += o.early_terminations;
    records += o.records;
    empty_space_queries += o.empty_space_queries;
  }
  // Every field as a JSON object keyed by the field names (what `dvrdiff render --stats`
  // prints).
  Json to_json() const;
};

// The result of a render.
struct Frame {
  Image image;                           // width x height of the spec, associated RGBA
  std::optional<SampleRecords> records;  // present when RenderOptions::records was set
  // What records_alpha and records_until left out, per pixel, from the engines whose
  // records of one pixel overlap in depth (splatting, coherent projection; empty from the
  // ray caster, whose records follow each other in depth): every record that starts before
  // records_complete_to[p] was kept (+inf: none was left out; -inf: not known), and the
  // first records_prefix[p] records are the pixel's first records in order.
  std::vector<float> records_complete_to;
  std::vector<std::uint32_t> records_prefix;
  FrameStats stats;
};

}  // namespace dvrdiff
