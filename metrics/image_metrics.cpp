// Image-level metrics: MAE, RMSE, PSNR, SSIM per channel; difference images.
#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "base/error.hpp"
#include "metrics/metrics.hpp"
#include "metrics/summary_impl.hpp"

namespace dvrdiff::metrics {

const char* channel_name(Channel c) noexcept {
  switch (c) {
    case Channel::R: return "R";
    case Channel::G: return "G";
    case Channel::B: return "B";
    case Channel::A: return "A";
    case Channel::Grey: return "grey";
  }
  return "?";
}

double channel_value(const Rgba& p, Channel c) noexcept {
  switch (c) {
    case Channel::R: return p.r;
    case Channel::G: return p.g;
    case Channel::B: return p.b;
    case Channel::A: return p.a;
    case Channel::Grey: return grey(p.r, p.g, p.b);
  }
  return 0;
}

Summary summarize(std::span<const float> values) noexcept {
  return detail::summarize_where(values, [](float v) { return std::isfinite(v); });
}

Summary summarize(std::span<const std::int32_t> values) noexcept {
  return detail::summarize_where(values, [](std::int32_t v) { return v != -1; });
}

double ImageComparison::nonblack_percent() const noexcept {
  return pixels ? 100.0 * double(nonblack_pixels) / double(pixels) : 0.0;
}
double ImageComparison::differing_percent() const noexcept {
  return pixels ? 100.0 * double(differing_pixels) / double(pixels) : 0.0;
}

namespace {

void check_sizes(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height())
    throw Error(ErrorKind::Size, "the images differ in size: " + std::to_string(a.width()) + "x" +
                                      std::to_string(a.height()) + " and " +
                                      std::to_string(b.width()) + "x" +
                                      std::to_string(b.height()));
}

bool not_black(const Rgba& p, double threshold) noexcept {
  return p.r >= threshold || p.g >= threshold || p.b >= threshold || p.a >= threshold;
}

std::vector<double> gaussian_window(int size, double sigma) {
  std::vector<double> w(static_cast<std::size_t>(size));
  const int h = size / 2;
  double sum = 0;
  for (int i = 0; i < size; ++i) {
    const double x = i - h;
    w[std::size_t(i)] = std::exp(-x * x / (2 * sigma * sigma));
    sum += w[std::size_t(i)];
  }
  for (double& v : w) v /= sum;
  return w;
}

}  // namespace

std::optional<double> ssim(std::span<const float> a, std::span<const float> b, int width,
                           int height, const ImageMetricsOptions& o) {
  const int win = o.ssim_window;
  if (win < 3 || win % 2 == 0)
    throw Error(ErrorKind::Usage, "SSIM window " + std::to_string(win) + " (expected odd >= 3)");
  if (width < win || height < win) return std::nullopt;
  const std::vector<double> w = gaussian_window(win, o.ssim_sigma);
  const int ow = width - win + 1, oh = height - win + 1;
  const double c1 = (o.ssim_k1) * (o.ssim_k1), c2 = (o.ssim_k2) * (o.ssim_k2);
  // Horizontal pass of the five moments over every row, then the vertical pass per output row.
  const std::size_t hsize = std::size_t(ow) * std::size_t(height);
  std::vector<std::array<double, 5>> horiz(hsize);
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y < r.end(); ++y) {
      const float* ra = a.data() + std::size_t(y) * std::size_t(width);
      const float* rb = b.data() + std::size_t(y) * std::size_t(width);
      for (int x = 0; x < ow; ++x) {
        std::array<double, 5> m{0, 0, 0, 0, 0};
        for (int k = 0; k < win; ++k) {
          const double va = ra[x + k], vb = rb[x + k], wk = w[std::size_t(k)];
          m[0] += wk * va;
          m[1] += wk * vb;
          m[2] += wk * va * va;
          m[3] += wk * vb * vb;
          m[4] += wk * va * vb;
        }
        horiz[std::size_t(y) * std::size_t(ow) + std::size_t(x)] = m;
      }
    }
  });
  std::vector<double> row_sums(static_cast<std::size_t>(oh), 0.0);
  tbb::parallel_for(tbb::blocked_range<int>(0, oh), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y < r.end(); ++y) {
      double sum = 0;
      for (int x = 0; x < ow; ++x) {
        std::array<double, 5> m{0, 0, 0, 0, 0};
        for (int k = 0; k < win; ++k) {
          const auto& h = horiz[std::size_t(y + k) * std::size_t(ow) + std::size_t(x)];
          const double wk = w[std::size_t(k)];
          for (int i = 0; i < 5; ++i) m[std::size_t(i)] += wk * h[std::size_t(i)];
        }
        const double mu_a = m[0], mu_b = m[1];
        const double var_a = m[2] - mu_a * mu_a, var_b = m[3] - mu_b * mu_b;
        const double cov = m[4] - mu_a * mu_b;
        sum += ((2 * mu_a * mu_b + c1) * (2 * cov + c2)) /
               ((mu_a * mu_a + mu_b * mu_b + c1) * (var_a + var_b + c2));
      }
      row_sums[std::size_t(y)] = sum;
    }
  });
  double total = 0;
  for (const double s : row_sums) total += s;  // fixed order: deterministic
  return total / (double(ow) * double(oh));
}

std::vector<float> channel_plane(const Image& image, Channel c) {
  std::vector<float> out(image.pixel_count());
  const auto& px = image.pixels();
  for (std::size_t i = 0; i < px.size(); ++i) out[i] = float(channel_value(px[i], c));
  return out;
}

ImageComparison compare_images(const Image& a, const Image& b, const ImageMetricsOptions& o) {
  check_sizes(a, b);
  ImageComparison r;
  r.width = a.width();
  r.height = a.height();
  r.pixels = a.pixel_count();
  struct Acc {
    double abs = 0, sq = 0, max = 0, abs_nb = 0, sq_nb = 0;
  };
  std::array<Acc, kChannelCount> acc{};
  const auto& pa = a.pixels();
  const auto& pb = b.pixels();
  const double th = o.black_threshold;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const bool nba = not_black(pa[i], th), nbb = not_black(pb[i], th);
    const bool nb = nba || nbb;
    r.nonblack_a += nba;
    r.nonblack_b += nbb;
    r.nonblack_pixels += nb;
    bool differs = false;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      const double d = std::abs(channel_value(pa[i], Channel(c)) - channel_value(pb[i], Channel(c)));
      acc[c].abs += d;
      acc[c].sq += d * d;
      acc[c].max = std::max(acc[c].max, d);
      if (nb) {
        acc[c].abs_nb += d;
        acc[c].sq_nb += d * d;
      }
      if (c < 4 && d >= th) differs = true;
    }
    r.differing_pixels += differs;
  }
  const double n = double(std::max<std::size_t>(r.pixels, 1));
  const double nnb = double(std::max<std::size_t>(r.nonblack_pixels, 1));
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    ChannelMetrics& m = r.channels[c];
    m.mae = acc[c].abs / n;
    const double mse = acc[c].sq / n;
    m.rmse = std::sqrt(mse);
    m.max_abs = acc[c].max;
    m.mae_nonblack = r.nonblack_pixels ? acc[c].abs_nb / nnb : 0.0;
    m.rmse_nonblack = r.nonblack_pixels ? std::sqrt(acc[c].sq_nb / nnb) : 0.0;
    if (mse > 0) m.psnr_db = 10.0 * std::log10(1.0 / mse);
    if (o.ssim) {
      const auto pla = channel_plane(a, Channel(c));
      const auto plb = channel_plane(b, Channel(c));
      m.ssim = ssim(pla, plb, r.width, r.height, o);
    }
  }
  return r;
}

Image difference_image(const Image& a, const Image& b) {
  check_sizes(a, b);
  Image d(a.width(), a.height());
  std::vector<float> g(a.pixel_count());
  const auto& pa = a.pixels();
  const auto& pb = b.pixels();
  auto& pd = d.pixels();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    pd[i] = {std::abs(pa[i].r - pb[i].r), std::abs(pa[i].g - pb[i].g), std::abs(pa[i].b - pb[i].b),
             std::abs(pa[i].a - pb[i].a)};
    g[i] = float(std::abs(grey(pa[i].r, pa[i].g, pa[i].b) - grey(pb[i].r, pb[i].g, pb[i].b)));
  }
  d.set_channel("grey", std::move(g));
  return d;
}

Image flatten_records(const SampleRecords& r, OpticalModel model) {
  Image img(std::max(1, r.width()), std::max(1, r.height()));
  for (std::size_t p = 0; p < r.pixel_count(); ++p) {
    double c[3] = {0, 0, 0}, a = 0;
    for (const auto& s : r.pixel(p)) {
      if (model == OpticalModel::Mip) {
        c[0] = s.r, c[1] = s.g, c[2] = s.b, a = s.alpha;
      } else if (model == OpticalModel::Emission) {
        c[0] += s.r, c[1] += s.g, c[2] += s.b, a += (1 - a) * s.alpha;
      } else {
        c[0] += (1 - a) * s.r, c[1] += (1 - a) * s.g, c[2] += (1 - a) * s.b, a += (1 - a) * s.alpha;
      }
    }
    img.pixels()[p] = {float(c[0]), float(c[1]), float(c[2]), float(a)};
  }
  return img;
}

}  // namespace dvrdiff::metrics
