// render_over_ranks() over ranks that are threads of this process (tests/support/
// thread_transport.hpp): the image composited over the ranks by radix-k, for rank counts and
// radices that give one round (direct send), binary swap, mixed rounds and a prime count,
// is the render of the whole volume; one round gives the bits of compositing every share on
// one rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>

#include "data/generators.hpp"
#include "render/bricks.hpp"
#include "render/render.hpp"
#include "specs/presets.hpp"
#include "tests/support/thread_transport.hpp"
#include "workflow/bricks.hpp"

namespace dvrdiff::workflow {
namespace {

Spec test_spec() {
  Spec s = preset_spec("levoy");
  s.image.width = 40;  // 40 x 23 pixels: parts of uneven sizes
  s.image.height = 23;
  s.view.eye = {1.9, 1.2, 2.3};
  s.classification.surface.type = SurfaceType::None;
  // A 24-sample checkerboard of 4-sample checks: cells enough for 16 bricks.
  s.scene.volume.generator.n = 24;
  s.scene.volume.generator.d = 4;
  return s;
}

// Rank 0's frame and account of a render over `ranks` thread ranks.
Frame render_on(int ranks, const Spec& spec, int radix, BrickRun& run) {
  Mailboxes boxes(ranks);
  Frame frame;
  std::vector<std::string> errors(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      ThreadTransport t(boxes, r);
      RenderOptions o;
      o.threads = 1;
      try {
        std::optional<Frame> f = render_over_ranks(t, spec, o, radix, r == 0 ? &run : nullptr);
        EXPECT_EQ(f.has_value(), r == 0);
        if (f) frame = std::move(*f);
      } catch (const std::exception& e) {
        errors[std::size_t(r)] = e.what();
      }
    });
  for (auto& t : threads) t.join();
  for (int r = 0; r < ranks; ++r) EXPECT_EQ(errors[std::size_t(r)], "") << "rank " << r;
  return frame;
}

double largest_difference(const Image& a, const Image& b) {
  double d = 0;
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    const Rgba &x = a.pixels()[p], &y = b.pixels()[p];
    d = std::max({d, double(std::abs(x.r - y.r)), double(std::abs(x.g - y.g)), double(std::abs(x.b - y.b)),
                  double(std::abs(x.a - y.a))});
  }
  return d;
}

TEST(RenderRanks, RadixKCompositesTheWholeRender) {
  const Spec s = test_spec();
  const Volume volume = data::make_volume(s.scene.volume);
  const Frame whole = render(s, volume);
  ASSERT_GT(std::count_if(whole.image.pixels().begin(), whole.image.pixels().end(),
                          [](const Rgba& c) { return c.a > 0.2f && c.a < 0.99f; }),
            100);
  for (int ranks : {2, 3, 6, 8, 12, 16}) {
    // One round: every part composited from every share on its rank, as rank 0 would.
    const Frame one_process = bricks::render_bricks(s, volume, ranks, {});
    for (int radix : {2, 3, 8}) {
      SCOPED_TRACE(std::to_string(ranks) + " ranks, radix " + std::to_string(radix));
      BrickRun run;
      const Frame f = render_on(ranks, s, radix, run);
      ASSERT_EQ(f.image.pixel_count(), whole.image.pixel_count());
      EXPECT_EQ(run.radix_rounds, bricks::radix_rounds(ranks, radix));
      EXPECT_LE(largest_difference(f.image, whole.image), 1e-6);
      if (run.radix_rounds.size() == 1) {
        EXPECT_EQ(f.image.pixels(), one_process.image.pixels());
      } else {
        EXPECT_LE(largest_difference(f.image, one_process.image), 1e-6);
      }
      EXPECT_EQ(f.stats.intervals_composited, one_process.stats.intervals_composited);
    }
  }
}

}  // namespace
}  // namespace dvrdiff::workflow
