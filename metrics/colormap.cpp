// Colormaps, metric maps with colour bars, a 5x7 pixel font, and 8-bit PNG output.
#include "metrics/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/image.hpp"
#include "io/png.hpp"

namespace dvrdiff::metrics {
namespace {

// Viridis: entries 0, 8, 16, ..., 240, 244, 248, 252 and 255 of the published 256-entry
// table (matplotlib's _cm_listed.py / BIDS mpl-colormaps, CC0); linear in between, within
// 0.0035 (under one 8-bit step) of the table.
constexpr int kViridisAnchors = 35;
constexpr int kViridisIndex[kViridisAnchors] = {0,   8,   16,  24,  32,  40,  48,  56,  64,
                                                72,  80,  88,  96,  104, 112, 120, 128, 136,
                                                144, 152, 160, 168, 176, 184, 192, 200, 208,
                                                216, 224, 232, 240, 244, 248, 252, 255};
constexpr double kViridis[kViridisAnchors][3] = {
    {0.267004, 0.004874, 0.329415}, {0.277018, 0.050344, 0.375715}, {0.282327, 0.094955, 0.417331},
    {0.282884, 0.135920, 0.453427}, {0.278826, 0.175490, 0.483397}, {0.270595, 0.214069, 0.507052},
    {0.258965, 0.251537, 0.524736}, {0.244972, 0.287675, 0.537260}, {0.229739, 0.322361, 0.545706},
    {0.214298, 0.355619, 0.551184}, {0.199430, 0.387607, 0.554642}, {0.185556, 0.418570, 0.556753},
    {0.172719, 0.448791, 0.557885}, {0.160665, 0.478540, 0.558115}, {0.149039, 0.508051, 0.557250},
    {0.137770, 0.537492, 0.554906}, {0.127568, 0.566949, 0.550556}, {0.120565, 0.596422, 0.543611},
    {0.120638, 0.625828, 0.533488}, {0.132268, 0.655014, 0.519661}, {0.157851, 0.683765, 0.501686},
    {0.196571, 0.711827, 0.479221}, {0.246070, 0.738910, 0.452024}, {0.304148, 0.764704, 0.419943},
    {0.369214, 0.788888, 0.382914}, {0.440137, 0.811138, 0.340967}, {0.515992, 0.831158, 0.294279},
    {0.595839, 0.848717, 0.243329}, {0.678489, 0.863742, 0.189503}, {0.762373, 0.876424, 0.137064},
    {0.845561, 0.887322, 0.099702}, {0.886271, 0.892374, 0.095374}, {0.926106, 0.897330, 0.104071},
    {0.964894, 0.902323, 0.123941}, {0.993248, 0.906157, 0.143936}};

// 5x7 glyphs, one byte per row (bit 4 = leftmost column), for ' ' .. '~'; unknown = blank.
struct Glyph {
  char c;
  std::uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'a', {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}}, {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
    {'c', {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E}}, {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}}, {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
    {'g', {0x00, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E}}, {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'i', {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}}, {'j', {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0C}},
    {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}}, {'l', {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}}, {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'o', {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E}}, {'p', {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
    {'q', {0x00, 0x00, 0x0D, 0x13, 0x0F, 0x01, 0x01}}, {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}}, {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D}}, {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'w', {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A}}, {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
    {'y', {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}}, {'z', {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}}, {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}}, {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}}, {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}}, {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}}, {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {'*', {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00}}, {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}},
    {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
};

const std::uint8_t* glyph(char c) noexcept {
  for (const auto& g : kFont)
    if (g.c == c) return g.rows;
  return nullptr;
}

std::array<double, 3> hsv_to_rgb(double h, double s, double v) noexcept {
  h = std::fmod(h, 360.0);
  if (h < 0) h += 360.0;
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h / 60.0, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  if (h < 60) r = c, g = x;
  else if (h < 120) r = x, g = c;
  else if (h < 180) g = c, b = x;
  else if (h < 240) g = x, b = c;
  else if (h < 300) r = x, b = c;
  else r = c, b = x;
  return {r + m, g + m, b + m};
}

std::uint8_t to8(double v) noexcept {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

}  // namespace

const char* colormap_name(Colormap c) noexcept {
  return c == Colormap::Rainbow ? "rainbow" : "viridis";
}

std::array<double, 3> colormap_color(Colormap c, double t) noexcept {
  if (std::isnan(t)) return {0, 0, 0};
  t = std::clamp(t, 0.0, 1.0);
  if (c == Colormap::Rainbow) return hsv_to_rgb(240.0 * (1.0 - t), 1.0, 1.0);
  const double x = t * 255.0;
  int k = 0;
  while (k < kViridisAnchors - 2 && x > kViridisIndex[k + 1]) ++k;
  const double f = (x - kViridisIndex[k]) / double(kViridisIndex[k + 1] - kViridisIndex[k]);
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) out[std::size_t(i)] = kViridis[k][i] + f * (kViridis[k + 1][i] - kViridis[k][i]);
  return out;
}

RgbImage::RgbImage(int w, int h, std::array<std::uint8_t, 3> fill) : width(w), height(h) {
  rgb.resize(std::size_t(w) * std::size_t(h) * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill[0];
    rgb[i + 1] = fill[1];
    rgb[i + 2] = fill[2];
  }
}

std::optional<Range> finite_range(std::span<const float> values) noexcept {
  bool any = false;
  double lo = 0, hi = 0;
  for (const float v : values) {
    if (!std::isfinite(v)) continue;
    if (!any) lo = hi = v;
    lo = std::min(lo, double(v));
    hi = std::max(hi, double(v));
    any = true;
  }
  if (!any) return std::nullopt;
  if (hi == lo) return Range{lo - 0.5, hi + 0.5};
  return Range{lo, hi};
}

RgbImage map_values(std::span<const float> values, int width, int height, Colormap c, Range range) {
  RgbImage out(width, height);
  const double span = range.hi - range.lo;
  for (std::size_t i = 0; i < values.size() && i < std::size_t(width) * std::size_t(height); ++i) {
    const float v = values[i];
    if (!std::isfinite(v)) continue;
    const double t = span > 0 ? (double(v) - range.lo) / span : 0.5;
    const auto col = colormap_color(c, t);
    for (int k = 0; k < 3; ++k) out.rgb[i * 3 + std::size_t(k)] = to8(col[std::size_t(k)]);
  }
  return out;
}

void draw_text(RgbImage& image, int x, int y, const std::string& text,
               std::array<std::uint8_t, 3> colour, int scale) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::uint8_t* g = glyph(text[i]);
    if (g == nullptr) continue;
    const int gx = x + int(i) * 6 * scale;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col) {
        if (!(g[row] & (0x10 >> col))) continue;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx) {
            const int px = gx + col * scale + sx, py = y + row * scale + sy;
            if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
            std::uint8_t* p = image.at(px, py);
            p[0] = colour[0];
            p[1] = colour[1];
            p[2] = colour[2];
          }
      }
  }
}

std::string format_value(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  const double a = std::abs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-3))
    std::snprintf(buf, sizeof buf, "%.3g", v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

RgbImage map_with_colorbar(std::span<const float> values, int width, int height, Colormap c,
                           Range range, const MapLegend& legend) {
  const RgbImage map = map_values(values, width, height, c, range);
  const int longer = std::max(width, height);
  const int s = longer > 0 ? std::max(1, (legend.min_size + longer - 1) / longer) : 1;
  const int W = width * s, H = height * s;
  const int ts = H >= 200 ? 2 : 1;  // text scale
  const int line = 7 * ts + 4 * ts;
  const std::string lo = format_value(range.lo), hi = format_value(range.hi),
                    mid = format_value(0.5 * (range.lo + range.hi));
  const int label_chars = int(std::max({lo.size(), hi.size(), mid.size()}));
  const int margin = 4 * ts, bar_w = 12 * ts, gap = 6 * ts;
  const int total_w = std::max(margin + W + gap + bar_w + gap + label_chars * 6 * ts + margin,
                               margin + int(legend.title.size()) * 6 * ts + margin);
  const std::string note = legend.undefined_count > 0
                               ? "black: undefined (" + std::to_string(legend.undefined_count) + " px)"
                               : std::string();
  const int footer = note.empty() ? margin : line + margin;
  const int total_h = margin + line + H + footer;
  const int note_w = margin + int(note.size()) * 6 * ts + margin;
  RgbImage out(std::max(total_w, note_w), total_h, {255, 255, 255});
  const std::array<std::uint8_t, 3> ink{20, 20, 20};
  draw_text(out, margin, margin, legend.title, ink, ts);
  const int top = margin + line;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::uint8_t* src = map.at(x / s, y / s);
      std::uint8_t* dst = out.at(margin + x, top + y);
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    }
  const int bx = margin + W + gap;
  for (int y = 0; y < H; ++y) {
    const double t = H > 1 ? 1.0 - double(y) / double(H - 1) : 0.5;
    const auto col = colormap_color(c, t);
    for (int x = 0; x < bar_w; ++x) {
      std::uint8_t* dst = out.at(bx + x, top + y);
      for (int k = 0; k < 3; ++k) dst[k] = to8(col[std::size_t(k)]);
    }
  }
  const int lx = bx + bar_w + gap;
  draw_text(out, lx, top, hi, ink, ts);
  draw_text(out, lx, top + H / 2 - 7 * ts / 2, mid, ink, ts);
  draw_text(out, lx, top + H - 7 * ts, lo, ink, ts);
  if (!note.empty()) draw_text(out, margin, top + H + 4 * ts, note, ink, ts);
  return out;
}

void write_rgb_png(const RgbImage& image, const std::filesystem::path& path,
                   const std::string& spec_json) {
  Image img(image.width, image.height);
  auto& px = img.pixels();
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = {image.rgb[i * 3] / 255.0f, image.rgb[i * 3 + 1] / 255.0f, image.rgb[i * 3 + 2] / 255.0f,
             1.0f};
  io::write_png(img, {0, 0, 0}, path, spec_json);
}

}  // namespace dvrdiff::metrics
