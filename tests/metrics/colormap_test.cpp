// Colormaps, metric maps and their colour bars.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "io/png.hpp"
#include "metrics/colormap.hpp"

namespace dvrdiff::metrics {
namespace {

void expect_rgb(const std::array<double, 3>& c, double r, double g, double b, double tol = 1e-12) {
  EXPECT_NEAR(c[0], r, tol);
  EXPECT_NEAR(c[1], g, tol);
  EXPECT_NEAR(c[2], b, tol);
}

TEST(Colormap, RainbowRunsFromBlueThroughGreenToRed) {
  expect_rgb(colormap_color(Colormap::Rainbow, 0.0), 0, 0, 1);
  expect_rgb(colormap_color(Colormap::Rainbow, 0.25), 0, 1, 1);  // hue 180: cyan
  expect_rgb(colormap_color(Colormap::Rainbow, 0.5), 0, 1, 0);
  expect_rgb(colormap_color(Colormap::Rainbow, 0.75), 1, 1, 0);
  expect_rgb(colormap_color(Colormap::Rainbow, 1.0), 1, 0, 0);
  expect_rgb(colormap_color(Colormap::Rainbow, 7.0), 1, 0, 0);  // clamped
  expect_rgb(colormap_color(Colormap::Rainbow, NAN), 0, 0, 0);
}

TEST(Colormap, ViridisHitsThePublishedEntries) {
  // Entries 0, 64, 128, 192, 255 of the published table.
  expect_rgb(colormap_color(Colormap::Viridis, 0.0), 0.267004, 0.004874, 0.329415);
  expect_rgb(colormap_color(Colormap::Viridis, 64 / 255.0), 0.229739, 0.322361, 0.545706);
  expect_rgb(colormap_color(Colormap::Viridis, 128 / 255.0), 0.127568, 0.566949, 0.550556);
  expect_rgb(colormap_color(Colormap::Viridis, 192 / 255.0), 0.369214, 0.788888, 0.382914);
  expect_rgb(colormap_color(Colormap::Viridis, 1.0), 0.993248, 0.906157, 0.143936);
  // Between anchors, within one 8-bit step of the table (entries 4, 100, 236, 250).
  expect_rgb(colormap_color(Colormap::Viridis, 4 / 255.0), 0.272594, 0.025563, 0.353093, 3.5e-3);
  expect_rgb(colormap_color(Colormap::Viridis, 100 / 255.0), 0.166617, 0.463708, 0.558119, 3.5e-3);
  expect_rgb(colormap_color(Colormap::Viridis, 236 / 255.0), 0.804182, 0.882046, 0.114965, 3.5e-3);
  expect_rgb(colormap_color(Colormap::Viridis, 250 / 255.0), 0.945636, 0.899815, 0.112838, 3.5e-3);
  // Lightness grows monotonically (perceptual order): the green channel rises throughout.
  double last = -1;
  for (int i = 0; i <= 100; ++i) {
    const double g = colormap_color(Colormap::Viridis, i / 100.0)[1];
    EXPECT_GT(g, last);
    last = g;
  }
}

TEST(Maps, UndefinedPixelsAreBlackAndTheRangeIsTheData) {
  const std::vector<float> v{1, NAN, 3, INFINITY};
  const auto range = finite_range(v);
  ASSERT_TRUE(range.has_value());
  EXPECT_EQ(range->lo, 1);
  EXPECT_EQ(range->hi, 3);
  const RgbImage m = map_values(v, 2, 2, Colormap::Rainbow, *range);
  EXPECT_EQ(m.at(0, 0)[2], 255);  // lo: blue
  EXPECT_EQ(m.at(1, 0)[0], 0);    // NaN: black
  EXPECT_EQ(m.at(1, 0)[1], 0);
  EXPECT_EQ(m.at(1, 0)[2], 0);
  EXPECT_EQ(m.at(0, 1)[0], 255);  // hi: red
  EXPECT_EQ(m.at(1, 1)[0], 0);    // inf: black
  EXPECT_FALSE(finite_range(std::vector<float>{NAN}).has_value());
  const auto single = finite_range(std::vector<float>{2, 2});
  EXPECT_EQ(single->lo, 1.5);
  EXPECT_EQ(single->hi, 2.5);
}

TEST(Maps, ColourBarAndLabels) {
  std::vector<float> v(16 * 8);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i % 16);
  v[0] = NAN;
  MapLegend legend;
  legend.title = "NSD a=0.95";
  legend.undefined_count = 1;
  const RgbImage m = map_with_colorbar(v, 16, 8, Colormap::Viridis, {0, 15}, legend);
  // Scaled by 16 to reach 256 on the longer side, plus the bar and labels.
  EXPECT_GT(m.width, 256);
  EXPECT_GT(m.height, 128);
  // Somewhere right of the picture is the bar's top colour (viridis 1: yellow).
  bool found = false;
  for (int x = 256; x < m.width && !found; ++x)
    for (int y = 0; y < m.height && !found; ++y) {
      const auto* p = m.at(x, y);
      found = p[0] == 253 && p[1] == 231 && p[2] == 37;
    }
  EXPECT_TRUE(found);
  const auto path = std::filesystem::temp_directory_path() /
                    ("dvrdiff-colormap-test-" + std::to_string(::getpid()) + ".png");
  write_rgb_png(m, path);
  const io::PngImage back = io::read_png(path);
  EXPECT_EQ(back.width, m.width);
  EXPECT_EQ(back.rgb, m.rgb) << "8-bit values survive the PNG writer exactly";
  std::filesystem::remove(path);
}

TEST(Maps, FormatValue) {
  EXPECT_EQ(format_value(0.95123), "0.9512");
  EXPECT_EQ(format_value(-3), "-3");
  EXPECT_EQ(format_value(12345678), "1.23e+07");
  EXPECT_EQ(format_value(0), "0");
}

TEST(Maps, TextIsDrawn) {
  RgbImage img(40, 10, {255, 255, 255});
  draw_text(img, 1, 1, "0.5", {0, 0, 0});
  int ink = 0;
  for (std::size_t i = 0; i < img.rgb.size(); i += 3) ink += img.rgb[i] == 0;
  EXPECT_GT(ink, 10);
}

}  // namespace
}  // namespace dvrdiff::metrics
