// Float RGBA image buffers with named extra channels. Colours are linear and associated
// (premultiplied by alpha), as OpenEXR expects; pixel (x, y) has y = 0 at the top row.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dvrdiff {

// One pixel: linear colour premultiplied by alpha (r, g, b <= a for physical colours;
// a in [0, 1]).
struct Rgba {
  float r = 0, g = 0, b = 0, a = 0;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

// A named float channel beside RGBA (a metric map, say), written to EXR as its own channel.
struct ExtraChannel {
  std::string name;          // e.g. "NS_0.75"; must not be R, G, B or A
  std::vector<float> values;  // width * height, row-major
};

// A width x height RGBA float image, row-major, plus optional named extra channels.
class Image {
 public:
  Image() = default;  // 0 x 0
  // All pixels transparent black. Throws a Spec error unless width, height >= 1.
  Image(int width, int height);

  int width() const noexcept { return width_; }    // pixels
  int height() const noexcept { return height_; }  // pixels
  std::size_t pixel_count() const noexcept { return pixels_.size(); }  // width * height

  // Pixel (x, y), 0 <= x < width, 0 <= y < height (unchecked), y = 0 the top row.
  Rgba& at(int x, int y) noexcept { return pixels_[index(x, y)]; }
  const Rgba& at(int x, int y) const noexcept { return pixels_[index(x, y)]; }
  // y * width + x, the position of (x, y) in pixels().
  std::size_t index(int x, int y) const noexcept {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }
  std::vector<Rgba>& pixels() noexcept { return pixels_; }
  const std::vector<Rgba>& pixels() const noexcept { return pixels_; }

  // Adds (or replaces, keeping its position) a named channel of width * height values,
  // row-major. Throws an Internal error when the name is empty or R/G/B/A or the size is off.
  void set_channel(const std::string& name, std::vector<float> values);
  // The channel called `name`, or nullptr.
  const ExtraChannel* find_channel(const std::string& name) const noexcept;
  // The extra channels in the order they were added.
  const std::vector<ExtraChannel>& channels() const noexcept { return channels_; }

  friend bool operator==(const Image&, const Image&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<Rgba> pixels_;
  std::vector<ExtraChannel> channels_;
};

// Converts an associated-colour pixel to 8-bit RGB composited over `background`
// (c + (1 - a) background per channel, a clamped to [0, 1], background in [0, 1]; linear
// values, no sRGB curve, scaled by 255, rounded to nearest, clamped to [0, 255]; a
// non-finite channel gives 0).
std::array<std::uint8_t, 3> to_rgb8_over(const Rgba& p, const std::array<float, 3>& background);

}  // namespace dvrdiff
