// Float RGBA image buffers with named extra channels. Colours are linear and associated
// (premultiplied by alpha), as OpenEXR expects; pixel (x, y) has y = 0 at the top row.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dvrdiff {

struct Rgba {
  float r = 0, g = 0, b = 0, a = 0;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

struct ExtraChannel {
  std::string name;          // e.g. "NS_0.75"; must not be R, G, B or A
  std::vector<float> values;  // width * height, row-major
};

class Image {
 public:
  Image() = default;
  Image(int width, int height);  // all pixels transparent black

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  std::size_t pixel_count() const noexcept { return pixels_.size(); }

  Rgba& at(int x, int y) noexcept { return pixels_[index(x, y)]; }
  const Rgba& at(int x, int y) const noexcept { return pixels_[index(x, y)]; }
  std::size_t index(int x, int y) const noexcept {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }
  std::vector<Rgba>& pixels() noexcept { return pixels_; }
  const std::vector<Rgba>& pixels() const noexcept { return pixels_; }

  // Adds (or replaces) a named channel; throws when the name is R/G/B/A or the size is off.
  void set_channel(const std::string& name, std::vector<float> values);
  const ExtraChannel* find_channel(const std::string& name) const noexcept;
  const std::vector<ExtraChannel>& channels() const noexcept { return channels_; }

  friend bool operator==(const Image&, const Image&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<Rgba> pixels_;
  std::vector<ExtraChannel> channels_;
};

// Converts an associated-colour pixel to 8-bit RGB composited over `background`
// (linear values, rounded to nearest, clamped to [0, 255]).
std::array<std::uint8_t, 3> to_rgb8_over(const Rgba& p, const std::array<float, 3>& background);

}  // namespace dvrdiff
