#include "model/image.hpp"

#include <algorithm>
#include <cmath>

#include "base/error.hpp"

namespace dvrdiff {

Image::Image(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1)
    throw Error(ErrorKind::Spec, "image size " + std::to_string(width) + "x" +
                                     std::to_string(height) + " (expected at least 1x1)");
  pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
}

void Image::set_channel(const std::string& name, std::vector<float> values) {
  if (name.empty() || name == "R" || name == "G" || name == "B" || name == "A")
    throw Error(ErrorKind::Internal, "image channel name \"" + name + "\" is reserved or empty");
  if (values.size() != pixels_.size())
    throw Error(ErrorKind::Internal, "image channel \"" + name + "\" has " +
                                         std::to_string(values.size()) + " values for " +
                                         std::to_string(pixels_.size()) + " pixels");
  for (auto& c : channels_)
    if (c.name == name) {
      c.values = std::move(values);
      return;
    }
  channels_.push_back({name, std::move(values)});
}

const ExtraChannel* Image::find_channel(const std::string& name) const noexcept {
  for (const auto& c : channels_)
    if (c.name == name) return &c;
  return nullptr;
}

std::array<std::uint8_t, 3> to_rgb8_over(const Rgba& p, const std::array<float, 3>& background) {
  const float rest = 1.0f - std::clamp(p.a, 0.0f, 1.0f);
  const float c[3] = {p.r + rest * background[0], p.g + rest * background[1],
                      p.b + rest * background[2]};
  std::array<std::uint8_t, 3> out{};
  for (int i = 0; i < 3; ++i) {
    const float v = std::isfinite(c[i]) ? std::clamp(c[i], 0.0f, 1.0f) : 0.0f;
    out[i] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
  }
  return out;
}

}  // namespace dvrdiff
