// Image-level metrics against values computed by hand on tiny images.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "base/error.hpp"
#include "metrics/metrics.hpp"

namespace dvrdiff::metrics {
namespace {

Image two_by_two(std::array<Rgba, 4> px) {
  Image img(2, 2);
  for (std::size_t i = 0; i < 4; ++i) img.pixels()[i] = px[i];
  return img;
}

// A = [(1,0,0,1) (0,0,0,0); (.5,.5,.5,1) (0,0,0,0)]
// B = [(.5,0,0,1) (0,0,0,0); (.5,.5,.5,.5) (.25,0,0,.25)]
Image image_a() { return two_by_two({Rgba{1, 0, 0, 1}, {}, {0.5f, 0.5f, 0.5f, 1}, {}}); }
Image image_b() {
  return two_by_two({Rgba{0.5f, 0, 0, 1}, {}, {0.5f, 0.5f, 0.5f, 0.5f}, {0.25f, 0, 0, 0.25f}});
}

TEST(ImageMetrics, MaeAndRmsePerChannelByHand) {
  const ImageComparison c = compare_images(image_a(), image_b());
  EXPECT_EQ(c.pixels, 4u);
  // R: |diff| = 0.5, 0, 0, 0.25.
  EXPECT_DOUBLE_EQ(c[Channel::R].mae, 0.75 / 4);
  EXPECT_NEAR(c[Channel::R].rmse, std::sqrt((0.25 + 0.0625) / 4), 1e-12);
  EXPECT_DOUBLE_EQ(c[Channel::R].mae255(), 0.75 / 4 * 255);
  EXPECT_NEAR(c[Channel::R].rmse255(), 255 * std::sqrt(0.078125), 1e-9);
  EXPECT_DOUBLE_EQ(c[Channel::R].max_abs, 0.5);
  // G, B: only nothing differs.
  EXPECT_DOUBLE_EQ(c[Channel::G].mae, 0.0);
  EXPECT_DOUBLE_EQ(c[Channel::B].rmse, 0.0);
  // A: 0, 0, 0.5, 0.25.
  EXPECT_DOUBLE_EQ(c[Channel::A].mae, 0.1875);
  // Grey = 0.2126 R + 0.7152 G + 0.0722 B: differs by 0.2126*0.5 and 0.2126*0.25.
  EXPECT_NEAR(c[Channel::Grey].mae, 0.2126 * 0.75 / 4, 1e-8);
  // PSNR of R: 10 log10(1 / 0.078125) = 10 log10(12.8).
  ASSERT_TRUE(c[Channel::R].psnr_db.has_value());
  EXPECT_NEAR(*c[Channel::R].psnr_db, 10 * std::log10(12.8), 1e-9);
  EXPECT_FALSE(c[Channel::G].psnr_db.has_value()) << "identical channel: infinite PSNR";
}

TEST(ImageMetrics, NonBlackPixelsByHand) {
  const ImageComparison c = compare_images(image_a(), image_b());
  // Pixel 1 is black in both; pixel 3 only in A.
  EXPECT_EQ(c.nonblack_a, 2u);
  EXPECT_EQ(c.nonblack_b, 3u);
  EXPECT_EQ(c.nonblack_pixels, 3u);
  EXPECT_DOUBLE_EQ(c.nonblack_percent(), 75.0);
  EXPECT_EQ(c.differing_pixels, 3u);
  EXPECT_DOUBLE_EQ(c[Channel::R].mae_nonblack, 0.75 / 3);
  EXPECT_NEAR(c[Channel::R].rmse_nonblack, std::sqrt(0.3125 / 3), 1e-12);
}

TEST(ImageMetrics, BlackThresholdIsHalfAnEightBitStep) {
  Image a(1, 2), b(1, 2);
  a.at(0, 0) = {0.4f / 255, 0, 0, 0};  // stored as 0 in 8 bits: black
  a.at(0, 1) = {0, 0, 0, 0.6f / 255};  // opacity alone makes a pixel non-black
  const ImageComparison c = compare_images(a, b);
  EXPECT_EQ(c.nonblack_a, 1u);
  ImageMetricsOptions exact;
  exact.black_threshold = 1e-30;
  EXPECT_EQ(compare_images(a, b, exact).nonblack_a, 2u);
}

TEST(ImageMetrics, NoNonBlackPixelGivesZeroNotNaN) {
  const Image a(3, 3), b(3, 3);
  const ImageComparison c = compare_images(a, b);
  EXPECT_EQ(c.nonblack_pixels, 0u);
  for (const auto& ch : c.channels) {
    EXPECT_EQ(ch.mae_nonblack, 0.0);
    EXPECT_EQ(ch.rmse_nonblack, 0.0);
  }
}

TEST(ImageMetrics, SizesMustMatch) {
  try {
    compare_images(Image(2, 2), Image(2, 3));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Size);
    EXPECT_NE(std::string(e.what()).find("2x2 and 2x3"), std::string::npos);
  }
}

TEST(Ssim, ConstantImagesByHand) {
  // sigma = 0 and covariance = 0: SSIM = (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1).
  const double c1 = 0.01 * 0.01;
  const double expected = (2 * 0.5 * 0.25 + c1) / (0.25 + 0.0625 + c1);
  for (const int n : {11, 12, 20}) {
    const std::vector<float> a(std::size_t(n * n), 0.5f), b(std::size_t(n * n), 0.25f);
    const auto s = ssim(a, b, n, n);
    ASSERT_TRUE(s.has_value());
    EXPECT_NEAR(*s, expected, 1e-12) << n;
  }
  const std::vector<float> small(100, 0.5f);
  EXPECT_FALSE(ssim(small, small, 10, 10).has_value()) << "smaller than the 11x11 window";
}

TEST(Ssim, OfAnImageWithItselfIsOneAndDropsWithNoise) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  const int n = 32;
  std::vector<float> a(std::size_t(n * n)), b(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = u(rng);
    b[i] = std::clamp(a[i] + 0.2f * (u(rng) - 0.5f), 0.0f, 1.0f);
  }
  EXPECT_NEAR(*ssim(a, a, n, n), 1.0, 1e-12);
  const double s = *ssim(a, b, n, n);
  EXPECT_LT(s, 0.99);
  EXPECT_GT(s, 0.5);
}

TEST(Ssim, StructureTermByHand) {
  // A 3x3 window with a huge sigma is a uniform mean: one window position over a 3x3 image.
  ImageMetricsOptions o;
  o.ssim_window = 3;
  o.ssim_sigma = 1e6;
  const std::vector<float> a{0, 1, 0, 1, 0, 1, 0, 1, 0};  // mean 4/9
  const std::vector<float> b{1, 0, 1, 0, 1, 0, 1, 0, 1};  // mean 5/9, b = 1 - a
  const double ma = 4.0 / 9, mb = 5.0 / 9;
  const double va = 4.0 / 9 - ma * ma, vb = 5.0 / 9 - mb * mb, cov = 0.0 - ma * mb;
  const double c1 = 1e-4, c2 = 9e-4;
  const double expected =
      ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
  EXPECT_NEAR(*ssim(a, b, 3, 3, o), expected, 1e-9);
  EXPECT_LT(expected, 0.0) << "anti-correlated structure";
}

TEST(DifferenceImage, PerChannelAndGrey) {
  const Image d = difference_image(image_a(), image_b());
  EXPECT_EQ(d.at(0, 0).r, 0.5f);
  EXPECT_EQ(d.at(0, 1).a, 0.5f);
  EXPECT_EQ(d.at(1, 1).r, 0.25f);
  const ExtraChannel* g = d.find_channel("grey");
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(g->values[0], 0.2126 * 0.5, 1e-7);
}

TEST(Summary, SkipsUndefinedValues) {
  const std::vector<float> v{1, NAN, 3, INFINITY};
  const Summary s = summarize(v);
  EXPECT_EQ(s.count, 2u);
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 3);
  EXPECT_EQ(s.mean, 2);
  const std::vector<std::int32_t> n{-1, 4, 6};
  EXPECT_EQ(summarize(n).mean, 5);
  EXPECT_FALSE(summarize(std::vector<float>{NAN}).defined());
}

}  // namespace
}  // namespace dvrdiff::metrics
