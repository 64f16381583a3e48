// Brick-parallel rendering over the ranks of a distributed run (docs/scale-out.md): rank r
// reads brick r of the spec's volume (its grid points and ghost layers only, where the file
// allows: render/bricks.hpp, data::read_volume with a ReadBox), renders its share of every
// ray or of its cells or voxels, and the shares are composited in visibility order. The
// frame equals the render of the whole volume within 1e-6 per channel, with the same
// records (tests/render/bricks_test.cpp, tests/mpi/render_ranks.sh).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "base/json_reader.hpp"
#include "model/frame.hpp"
#include "render/bricks.hpp"
#include "specs/spec.hpp"
#include "workflow/distribute.hpp"

namespace dvrdiff::workflow {

// Who rendered what, for `render --stats` (rank 0's account).
struct BrickRun {
  struct Part {
    int rank = 0;
    bricks::Brick brick;
    std::uint64_t bytes_read = 0;  // sample bytes read from the file (0 for a generated volume)
    bool whole_file = false;       // the file was read whole and cut (compressed or not raw/NRRD)
    double read_ms = 0, render_ms = 0;
    double wait_ms = 0;  // chained: waiting for the ranks in front (not in render_ms)
    std::uint64_t share_bytes = 0;  // what the rank sent to rank 0 (its share, or its band)
  };
  int ranks = 1;
  std::vector<Part> parts;   // by rank
  std::vector<int> order;    // the ranks front to back
  double composite_ms = 0;   // rank 0: waiting for the shares and compositing them
  bool chained = false;      // early termination across bricks (render_over_ranks)
  // The radices of the rounds the image was composited in over the ranks (radix-k); empty:
  // every share went to rank 0 (records, or chained).
  std::vector<int> radix_rounds;
  Json to_json() const;
};

// Renders spec's volume over the ranks of `transport`, one brick per rank. Every rank
// returns once its share is sent; rank 0 returns the composited frame (others: nullopt) and
// fills `run`. Throws what reading or rendering a brick throws (an Input error naming the
// file, a Spec error for what a brick cannot render: another engine, MIP, supersampling), a
// Usage error for more ranks than the grid has cells to cut, and a RecordLimitError when the
// records gathered on rank 0, and the frame made of them, pass options.max_record_bytes
// (each rank's own share is held to it as it renders).
// Without records the image is composited over the ranks by radix-k with rounds of at most
// `radix` (>= 2; bricks::radix_rounds: 8 composites up to 8 ranks in one round, direct send,
// and 64 in two; 2 is binary swap where the count is a power of two), and rank 0 receives
// each rank's final part; with records every share goes to rank 0.
// Chained (`chained`: early termination across bricks), the ranks render one after the
// other in visibility order, each starting from the composite the rank in front sends it
// (an image: 16 bytes per pixel), so that every ray stops where the whole render stops and
// the frame is the whole render's bit for bit; the ranks behind skip what those in front
// saturated, but the chain is sequential.
std::optional<Frame> render_over_ranks(Transport& transport, const Spec& spec, const RenderOptions& options,
                                       int radix = 8, BrickRun* run = nullptr, bool chained = false);

}  // namespace dvrdiff::workflow
