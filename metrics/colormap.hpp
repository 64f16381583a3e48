// Metric maps as pictures: a value per pixel through a colormap, undefined pixels black, with
// a colour bar labelled with the value range.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace dvrdiff::metrics {

enum class Colormap {
  // The classic rainbow the paper's maps use (few samples blue, many red): HSV hue from
  // 240 degrees (blue) down to 0 (red) at full saturation and value, through cyan, green
  // and yellow.
  Rainbow,
  // Viridis (van der Walt, Smith & Firing, matplotlib 2.0, 2015; CC0): perceptually uniform
  // in CAM02-UCS, readable in grey and by colour-blind readers. 35 anchors of the
  // published 256-entry table (entries 0, 8, ..., 240, 244, 248, 252, 255), interpolated
  // linearly in sRGB: within 0.0035 (under one 8-bit step) of the table.
  Viridis,
};
const char* colormap_name(Colormap c) noexcept;  // "rainbow", "viridis"

// The colour of t in [0, 1] (clamped; NaN gives black), as sRGB components in [0, 1].
std::array<double, 3> colormap_color(Colormap c, double t) noexcept;

// An 8-bit RGB picture, row-major, y = 0 at the top.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3
  RgbImage() = default;
  RgbImage(int w, int h, std::array<std::uint8_t, 3> fill = {0, 0, 0});
  std::uint8_t* at(int x, int y) noexcept {
    return rgb.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 3;
  }
  const std::uint8_t* at(int x, int y) const noexcept {
    return rgb.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 3;
  }
};

// A value range for a map: lo maps to t = 0 and hi to t = 1.
struct Range {
  double lo = 0, hi = 1;
};
// The range of the finite values (empty when there is none). A single value v gives
// [v - 0.5, v + 0.5] so that it lands in the middle of the map.
std::optional<Range> finite_range(std::span<const float> values) noexcept;

// The values (width * height, row-major) through the colormap over `range`; NaN and
// infinite values are black. Nothing else.
RgbImage map_values(std::span<const float> values, int width, int height, Colormap c,
                    Range range);

// A map with its legend: the picture (scaled up by an integer factor so that it is at least
// `min_size` pixels on its longer side), and to its right a vertical colour bar with the
// range's ends written at its top and bottom and the title above. Undefined pixels are black;
// the legend says so when `undefined_count` > 0.
struct MapLegend {
  std::string title;  // e.g. "NSD a=0.95" (ASCII; drawn with a built-in 5x7 font)
  std::size_t undefined_count = 0;
  int min_size = 256;
};
RgbImage map_with_colorbar(std::span<const float> values, int width, int height, Colormap c,
                           Range range, const MapLegend& legend);

// Draws ASCII text with the built-in 5x7 pixel font (scale 1: 6 pixels per character),
// clipped to the image; characters without a glyph are drawn as blanks.
void draw_text(RgbImage& image, int x, int y, const std::string& text,
               std::array<std::uint8_t, 3> colour, int scale = 1);

// A number as the colour bar writes it: up to 4 significant digits ("0.9512", "-3", "1.2e+04").
std::string format_value(double v);

// Writes the picture as an 8-bit RGB PNG, atomically (through io::write_png). Throws an
// Output error naming `path`.
void write_rgb_png(const RgbImage& image, const std::filesystem::path& path,
                   const std::string& spec_json = {});

}  // namespace dvrdiff::metrics
