// What a renderer returns: the image, the sample records when asked, and the frame stats
// whose counters show what was (and was not) computed.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "core/image.hpp"
#include "core/json_reader.hpp"
#include "core/sample_records.hpp"

namespace dvrdiff {

struct RenderOptions {
  int threads = 0;              // 0: all hardware threads
  bool records = false;         // keep sample records
  double records_alpha = 1.0;   // stop recording a pixel once its opacity reaches this
  // Called after each finished tile with (tiles done, tiles in all), from worker threads.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct FrameStats {
  double render_ms = 0;        // the render alone: no loading, no writing
  double setup_ms = 0;         // classification tables, empty-space scene (part of render_ms)
  double embree_ms = 0;        // building the Embree scene (part of setup_ms)
  int threads = 1;
  std::uint64_t rays = 0;
  std::uint64_t rays_hit = 0;            // rays that met the volume's domain
  std::uint64_t samples = 0;             // sample points reconstructed and classified
  std::uint64_t samples_skipped = 0;     // intervals in empty space, never evaluated
  std::uint64_t intervals_composited = 0;
  std::uint64_t gradient_evaluations = 0;
  std::uint64_t voxels_classified = 0;   // COLOR pipelines: grid points classified per frame
  std::uint64_t early_terminations = 0;
  std::uint64_t records = 0;
  std::uint64_t macrocells = 0;
  std::uint64_t macrocells_empty = 0;
  std::uint64_t empty_space_queries = 0;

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
  Json to_json() const;
};

struct Frame {
  Image image;
  std::optional<SampleRecords> records;
  FrameStats stats;
};

}  // namespace dvrdiff
