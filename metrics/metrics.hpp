// Image- and data-level comparison of two renderings (Kim, Wittenbrink & Pang, Sec. 6).
//
// Image level: MAE, RMSE, PSNR and SSIM per channel (R, G, B, A and grey), over all pixels
// and over non-black pixels, and difference images |A - B|.
// Data level, from the sample records of both renderings (model/sample_records.hpp): the
// threshold metrics NS_alpha, NSD_alpha, Corr_alpha and MeanCorr_alpha, the depth at which
// each ray reaches alpha and the cells it visited on the way.
// Every definition, with its units and its undefined cases, is in docs/metrics.md; the
// comments here are the short form. This header is a stable API: fields are only added.
//
// Conventions:
// * Images hold linear, associated (premultiplied) RGBA floats, y = 0 at the top; the
//   metrics compare the stored values, which are the colours composited over black.
// * Values are on the 0-1 scale; a "255" accessor or field gives the 0-255 scale
//   (value * 255, the scale the paper's tables mix with 0-1).
// * "Undefined" is never NaN inside a summary: a Summary counts only defined pixels and a
//   summary over no pixel has count 0 (its min, max and mean are then 0 and meaningless).
//   In per-pixel maps (std::vector<float>) undefined pixels are NaN; in integer maps -1.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "model/image.hpp"
#include "model/sample_records.hpp"
#include "specs/spec.hpp"

namespace dvrdiff::metrics {

// ---- Channels ------------------------------------------------------------------------------

enum class Channel { R = 0, G = 1, B = 2, A = 3, Grey = 4 };
inline constexpr std::array<Channel, 5> kChannels{Channel::R, Channel::G, Channel::B, Channel::A,
                                                  Channel::Grey};
inline constexpr std::size_t kChannelCount = 5;
const char* channel_name(Channel c) noexcept;  // "R", "G", "B", "A", "grey"

// Grey: the Rec. 709 (sRGB primaries) luminance of linear values,
// grey = 0.2126 R + 0.7152 G + 0.0722 B. Opacity does not enter it.
inline constexpr double kGreyR = 0.2126, kGreyG = 0.7152, kGreyB = 0.0722;
inline double grey(double r, double g, double b) noexcept {
  return kGreyR * r + kGreyG * g + kGreyB * b;
}
// The value of channel `c` of a pixel (Grey from R, G, B as above).
double channel_value(const Rgba& p, Channel c) noexcept;

// ---- Summaries -----------------------------------------------------------------------------

// Min, max and mean of the defined values of a map. count == 0: nothing was defined.
struct Summary {
  std::size_t count = 0;
  double min = 0, max = 0, mean = 0;
  bool defined() const noexcept { return count > 0; }
};
// Over the finite values of `values` (NaN and infinities are skipped).
Summary summarize(std::span<const float> values) noexcept;
// Over the values other than -1 (the "undefined" of integer maps).
Summary summarize(std::span<const std::int32_t> values) noexcept;

// ---- Image level ---------------------------------------------------------------------------

// The image a pixel's records composite to, front to back, under `model`: emission sums
// the colours, MIP takes the last record kept, every other model composites "over". For records read without their image
// (a deep EXR alone); a 0 x 0 record set gives a 1 x 1 transparent image.
Image flatten_records(const SampleRecords& records, OpticalModel model);


struct ImageMetricsOptions {
  // A pixel is black when each of its R, G, B and A is below this (0-1 scale). The default,
  // half an 8-bit step, calls black what an 8-bit image would store as 0 in every channel.
  double black_threshold = 0.5 / 255.0;
  // SSIM (Wang, Bovik, Sheikh & Simoncelli 2004): Gaussian window of `ssim_window` x
  // `ssim_window` pixels (odd, >= 3), standard deviation `ssim_sigma` pixels, weights
  // normalized to sum 1; C1 = (K1 L)^2, C2 = (K2 L)^2 with dynamic range L = 1 (0-1 scale).
  // The mean is over the window positions that lie wholly inside the image ("valid").
  bool ssim = true;
  int ssim_window = 11;
  double ssim_sigma = 1.5;
  double ssim_k1 = 0.01;
  double ssim_k2 = 0.03;
};

// One channel of an image comparison. All on the 0-1 scale (see the *255 helpers).
struct ChannelMetrics {
  double mae = 0;      // mean |A - B| over all N pixels: sum |A-B| / N
  double rmse = 0;     // sqrt(sum (A-B)^2 / N) over all pixels
  double max_abs = 0;  // max |A - B|
  // The same over the non-black pixels (those where A or B is not black); 0 when none.
  double mae_nonblack = 0;
  double rmse_nonblack = 0;
  // PSNR = 10 log10(1 / MSE) in dB (peak 1 on the 0-1 scale, identical to peak 255 on the
  // 0-255 scale); empty when MSE == 0 (identical channels: +infinity).
  std::optional<double> psnr_db;
  // Mean SSIM in [-1, 1]; empty when not asked for or when the image is smaller than the
  // window in either direction.
  std::optional<double> ssim;

  double mae255() const noexcept { return mae * 255.0; }
  double rmse255() const noexcept { return rmse * 255.0; }
  double mae_nonblack255() const noexcept { return mae_nonblack * 255.0; }
  double rmse_nonblack255() const noexcept { return rmse_nonblack * 255.0; }
};

struct ImageComparison {
  int width = 0, height = 0;
  std::size_t pixels = 0;           // width * height
  std::size_t nonblack_pixels = 0;  // pixels where A or B is not black
  std::size_t nonblack_a = 0, nonblack_b = 0;
  std::size_t differing_pixels = 0;  // pixels where |A - B| is not black (same threshold)
  std::array<ChannelMetrics, kChannelCount> channels{};  // indexed by Channel

  const ChannelMetrics& operator[](Channel c) const noexcept {
    return channels[static_cast<std::size_t>(c)];
  }
  double nonblack_percent() const noexcept;   // 100 * nonblack_pixels / pixels
  double differing_percent() const noexcept;  // 100 * differing_pixels / pixels
};

// Compares two images of the same size. Throws an Input error when the sizes differ.
ImageComparison compare_images(const Image& a, const Image& b,
                               const ImageMetricsOptions& options = {});

// Mean SSIM of two single-channel images (row-major, width x height, 0-1 scale) with the
// options' window and constants; empty when the image is smaller than the window.
std::optional<double> ssim(std::span<const float> a, std::span<const float> b, int width,
                           int height, const ImageMetricsOptions& options = {});

// |A - B| per channel as an image: R, G, B, A hold the absolute differences of each
// channel, and an extra channel "grey" holds |grey(A) - grey(B)|.
Image difference_image(const Image& a, const Image& b);

// One channel of an image, or of |A - B|, as a width*height array.
std::vector<float> channel_plane(const Image& image, Channel c);

// ---- Data level: one rendering ------------------------------------------------------------

// NS_alpha of one pixel: the number of records composited, front to back, up to and
// including the first whose accumulated opacity reaches alpha (accumulated_alpha >=
// float(alpha), compared in single precision as stored); -1 when the pixel never reaches
// it ("black" in the paper's maps). alpha in (0, 1].
std::int32_t ns_alpha(std::span<const SampleRecord> records, double alpha) noexcept;

// How deep each pixel's records must reach to be compared with `other`'s at `alphas`, for
// RenderOptions::records_until: raises until[p] (resized to other's pixel count, new values
// -inf) to the end (t1) of each record at which `other` reaches one of the alphas. Corr's
// window at an alpha ends at the deeper of the two records that reach it, so a rendering
// recorded to alpha with these depths has every record a comparison with `other` reads.
void deepen_records_until(std::vector<float>& until, const SampleRecords& other, std::span<const double> alphas);

// The depth at which the accumulated opacity reaches alpha, inside the record k that
// reaches it: t0 + f (t1 - t0), with f solving 1 - (1 - acc_before)(1 - alpha_k)^f = alpha
// (exact for an interval of constant extinction), clamped to [0, 1]. Same units as the
// records' t0/t1 (world units from the eye, or from the image plane for parallel views).
// NaN when the pixel never reaches alpha.
float depth_alpha(std::span<const SampleRecord> records, double alpha) noexcept;

// The number of distinct cells (or voxels) among the records counted by NS_alpha (their
// `source`, kNoSource not counted): the cells the ray visited, and got material from,
// before reaching alpha. -1 when the pixel never reaches alpha.
std::int32_t cells_alpha(std::span<const SampleRecord> records, double alpha);

// Per-pixel threshold maps of one rendering at one alpha.
struct ThresholdMaps {
  double alpha = 0;
  std::vector<std::int32_t> ns;    // NS_alpha, -1 where not reached
  std::vector<float> depth;        // depth_alpha, NaN where not reached
  std::vector<float> penetration;  // depth_alpha - t0 of the pixel's first record: the
                                   // distance travelled through material; NaN if not reached
  std::vector<std::int32_t> cells;  // cells_alpha, -1 where not reached
  std::size_t reached = 0;          // pixels that reach alpha
  std::size_t with_records = 0;     // pixels with at least one record
};
// The maps of every pixel. alpha in (0, 1] (a Usage error otherwise); threads: worker threads,
// 0 = all hardware threads.
ThresholdMaps threshold_maps(const SampleRecords& records, double alpha, int threads = 0);

// ---- Data level: two renderings ----------------------------------------------------------

// How the sample-colour vectors of the two renderings are paired for Corr.
enum class Pairing {
  Auto,        // Index when every compared pixel's records lie on the same depths, else
               // Registered (one rule for the whole image, never mixed)
  Index,       // record i of A with record i of B, i < max(NS_A, NS_B); a side with fewer
               // records gives 0 for the missing entries
  Registered,  // both onto common depths (see register_pixel)
};
const char* pairing_name(Pairing p) noexcept;  // "auto", "index", "registered"

// The paper leaves open what Corr correlates (Eq. 8: "the normalized sample color vectors
// along the viewing direction"); each reading is named (docs/metrics.md, "Readings of Corr").
enum class CorrValues {
  Composited,   // each record's contribution as composited: associated colour, opacity after
                // the interval-length correction (the default)
  Classified,   // each sample's classified colour (unassociated: colour / opacity) and its
                // opacity before the correction (SampleRecord::alpha_raw)
  Accumulated,  // the pixel's colour and opacity accumulated front to back after each record
};
enum class CorrForm {
  Pearson,  // Eq. 8, centred: undefined where a vector is constant (the default)
  Cosine,   // uncentred, E[V W] of the length-normalised vectors: defined where neither is 0
};
struct CorrReading {
  CorrValues values = CorrValues::Composited;
  CorrForm form = CorrForm::Pearson;
  // Drop the leading entries in which one side is still empty (all channels 0), so that
  // the vectors start where both renderings have begun to contribute.
  bool drop_leading = false;
  bool is_default() const noexcept {
    return values == CorrValues::Composited && form == CorrForm::Pearson && !drop_leading;
  }
  friend bool operator==(const CorrReading&, const CorrReading&) = default;
};
// "values=composited,form=pearson,leading=keep": every part named.
std::string corr_reading_string(const CorrReading& r);
// Parses "key=value,..." with keys values (composited|classified|accumulated), form
// (pearson|cosine) and leading (keep|drop), each optional; "" or "default" is the default.
// A Usage error names `where`, the part and what was expected.
CorrReading parse_corr_reading(std::string_view text, const std::string& where = "--corr");

// Pearson's correlation cov(V, W) / (sigma_V sigma_W), computed in double with two passes.
// Empty (undefined) when n < 2 or either vector has zero variance: sum (v - mean)^2 <=
// n (1e-6 max|v|)^2, i.e. a spread below single-precision resolution, which includes an
// exactly constant vector. Throws an Error of kind Size (exit 5) when the sizes differ.
std::optional<double> pearson(std::span<const double> v, std::span<const double> w);

// The registered sample vectors of one pixel, one entry per common sub-interval, with the
// values of channels R, G, B, A, grey (index by Channel).
struct RegisteredVectors {
  std::vector<double> t0, t1;  // the common sub-intervals, front to back
  std::vector<std::array<double, kChannelCount>> a, b;
};
// Registration onto common depths: the boundaries are the t0 and t1 of every record of A and
// B that begins before `end`, plus `end`, sorted, with boundaries closer than
// `tolerance * max(1, |t|)` merged. Each sub-interval between neighbouring boundaries that
// at least one record of A or B covers becomes one entry; there, each side's value is the
// sum of the associated colours (and opacities) of its records covering it, each record's
// value held constant over its whole interval, and 0 where none does (records are only kept
// where the contribution is non-zero, so a gap is transparent). A zero-length record (a point
// sample, e.g. MIP) makes a zero-length entry at its depth. When A and B lie on the same
// intervals, this gives exactly the index-by-index vectors. Sorted, non-overlapping records
// of positive length (ray casting, cell projection) take a linear-time path;
// `general_algorithm` forces the general one (same result; for tests).
RegisteredVectors register_pixel(std::span<const SampleRecord> a, std::span<const SampleRecord> b,
                                 double end, double tolerance = 1e-5, bool general_algorithm = false);

// Whether the first n records of a and b lie on the same intervals (|dt0|, |dt1| <=
// tolerance * max(1, |t|)); false when either has fewer than n records.
bool same_depths(std::span<const SampleRecord> a, std::span<const SampleRecord> b, std::size_t n,
                 double tolerance = 1e-5) noexcept;

// Why Corr is undefined at a pixel.
enum class CorrStatus : std::uint8_t {
  Defined = 0,
  NotReached,    // A or B (or both) never reaches alpha: no pixel for NSD or Corr
  ZeroVariance,  // a vector has zero variance (or fewer than 2 entries)
  RecordsCut,    // the window runs past the end of a side's records, which were cut there
                 // (rendered with records_alpha or early termination below the opacity
                 // the window needs), so the vectors would be incomplete
};
const char* corr_status_name(CorrStatus s) noexcept;

struct DataMetricsOptions {
  std::vector<double> alphas{0.75, 0.95};  // thresholds, each in (0, 1]
  Pairing pairing = Pairing::Auto;
  CorrReading corr;  // what Corr correlates, and how
  double depth_tolerance = 1e-5;  // relative, for same_depths and register_pixel
  // The opacity at which each side's records stop (RenderOptions::records_alpha, or the
  // spec's early-termination threshold when lower): a pixel whose last record's accumulated
  // opacity reaches it may have had more contributions that were not recorded. 1: complete.
  double cut_alpha_a = 1.0;
  double cut_alpha_b = 1.0;
  // What the engine says it left out of each side's records (Frame::records_complete_to
  // and Frame::records_prefix, one value per pixel; empty: not known). Without them, records
  // that overlap in depth and were cut count as cut for Corr wherever they are cut.
  std::span<const float> complete_to_a, complete_to_b;
  std::span<const std::uint32_t> prefix_a, prefix_b;
  int threads = 0;  // 0 = all hardware threads
};

// Corr of one channel at one alpha.
struct CorrChannel {
  std::vector<float> map;  // per pixel, NaN where undefined
  Summary summary;         // summary.mean is MeanCorr_alpha over the defined pixels
  std::size_t zero_variance = 0;  // pixels where both reach alpha but a vector is constant
};

// Everything at one alpha.
struct AlphaComparison {
  double alpha = 0;
  ThresholdMaps a, b;
  std::vector<std::int32_t> nsd;  // NS_A - NS_B where both reach alpha; INT32_MIN elsewhere
  Summary nsd_summary;            // (min, max, mean) of NSD over the pixels where both reach
  std::size_t reached_a = 0, reached_b = 0, reached_both = 0;
  std::size_t records_cut = 0;  // pixels where both reach but Corr is RecordsCut
  std::array<CorrChannel, kChannelCount> corr{};  // indexed by Channel
  // Pixels where both reach alpha and the records up to the window lie on the same depths.
  std::size_t depth_matched = 0;

  const CorrChannel& operator[](Channel c) const noexcept {
    return corr[static_cast<std::size_t>(c)];
  }
  // NSD as floats (NaN where undefined), for maps and files.
  std::vector<float> nsd_float() const;
};

struct DataComparison {
  int width = 0, height = 0;
  Pairing pairing = Pairing::Index;  // what was used: Index or Registered, never Auto
  Pairing requested = Pairing::Auto;
  std::string pairing_reason;        // one sentence saying why, for every report
  CorrReading corr;                  // the reading Corr was computed under
  std::vector<AlphaComparison> alphas;  // in the order of options.alphas
  std::vector<std::int32_t> records_a, records_b;  // records per pixel
  std::vector<std::int32_t> cells_a, cells_b;      // distinct cells over all records per pixel
};

// Compares the records of two renderings of the same size at every alpha of the options.
// For each pixel where both reach alpha, with n = max(NS_A, NS_B) and the window end
// E = max(t1 of A's record NS_A, t1 of B's record NS_B):
// * NSD = NS_A - NS_B;
// * Index pairing: V = A's records [0, n), W = B's records [0, n);
//   Registered pairing: register_pixel(A, B, E);
// * Corr per channel = pearson(V_c, W_c) for c in R, G, B (associated colour), A (opacity
//   as composited) and grey (of the associated colours).
// Auto picks Index when same_depths(A, B, n) holds at every such pixel of every alpha, and
// Registered otherwise. Throws an Input error when the sizes differ and a Usage error for an
// alpha outside (0, 1].
DataComparison compare_records(const SampleRecords& a, const SampleRecords& b,
                               const DataMetricsOptions& options = {});

// compare_records over the image band by band, for renderings whose records are made one band
// of rows at a time (RenderOptions::rows) and never held whole: add() each pixel once, in
// bands in image order, then finish() gives exactly (bit for bit) what compare_records gives
// for the whole records. The options' spans (complete_to_*, prefix_*) are read by add() at
// the band's pixels and must stay valid until the last add(). Under auto pairing a band
// added before any pixel's depths differ also keeps Corr registered onto common depths aside
// (twice the Corr work there), since a later band may decide the pairing.
class RecordsComparison {
 public:
  // Throws as compare_records for the options.
  RecordsComparison(int width, int height, const DataMetricsOptions& options);
  ~RecordsComparison();
  RecordsComparison(RecordsComparison&&) noexcept;
  RecordsComparison& operator=(RecordsComparison&&) noexcept;
  // Compares pixels [p0, p1) of a and b (records of the whole image's size, of which only
  // these pixels are read). Throws an Input error of kind Size when a and b differ in size.
  void add(const SampleRecords& a, const SampleRecords& b, std::size_t p0, std::size_t p1);
  // The comparison of every pixel added (once).
  DataComparison finish();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Corr (R, G, B, A, grey) of one pixel under a fixed pairing, as compare_records computes it;
// `status` tells why a channel is empty. alpha in (0, 1]; pairing must be Index or
// Registered (a Usage error otherwise); cut_alpha_a/b as in DataMetricsOptions (1: complete
// records); tolerance: relative depth tolerance, as DataMetricsOptions::depth_tolerance.
struct PixelCorr {
  CorrStatus status = CorrStatus::NotReached;  // Defined when at least one channel is
  std::array<std::optional<double>, kChannelCount> corr{};
  std::int32_t ns_a = -1, ns_b = -1;
  std::size_t entries = 0;  // length of the paired vectors
};
PixelCorr pixel_corr(std::span<const SampleRecord> a, std::span<const SampleRecord> b,
                     double alpha, Pairing pairing, double cut_alpha_a = 1.0,
                     double cut_alpha_b = 1.0, double tolerance = 1e-5, const CorrReading& reading = {});

}  // namespace dvrdiff::metrics
