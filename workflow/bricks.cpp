#include "workflow/bricks.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <sstream>

#include "base/error.hpp"
#include "data/generators.hpp"
#include "data/volume_file.hpp"
#include "pipeline/plan.hpp"

namespace dvrdiff::workflow {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The messages of a brick-parallel render: each rank's value range to rank 0, the whole
// range back, then each rank's share (its account and the share's bytes).
enum Tag : int { kRange = 21, kWholeRange = 22, kShare = 23, kFront = 24 };

std::string range_bytes(ValueRange r) {
  std::string out(2 * sizeof(float), '\0');
  std::memcpy(out.data(), &r.min, sizeof(float));
  std::memcpy(out.data() + sizeof(float), &r.max, sizeof(float));
  return out;
}
ValueRange range_of(const std::string& bytes) {
  if (bytes.size() != 2 * sizeof(float)) throw Error(ErrorKind::Internal, "brick-parallel render: a bad range message");
  ValueRange r;
  std::memcpy(&r.min, bytes.data(), sizeof(float));
  std::memcpy(&r.max, bytes.data() + sizeof(float), sizeof(float));
  return r;
}

std::string account_text(const BrickRun::Part& p) {
  std::ostringstream s;
  s.precision(17);
  s << p.bytes_read << ' ' << (p.whole_file ? 1 : 0) << ' ' << p.read_ms << ' ' << p.render_ms;
  return s.str();
}
void read_account(const std::string& text, BrickRun::Part& p) {
  std::istringstream s(text);
  int whole = 0;
  s >> p.bytes_read >> whole >> p.read_ms >> p.render_ms;
  if (!s) throw Error(ErrorKind::Internal, "brick-parallel render: a bad account message");
  p.whole_file = whole != 0;
}

Json dims_json(const Dims& d) { return Json::array({d[0], d[1], d[2]}); }

}  // namespace

Json BrickRun::to_json() const {
  Json j;
  j["ranks"] = ranks;
  Json list = Json::array();
  for (const Part& p : parts) {
    Json b;
    b["rank"] = p.rank;
    b["owned_lo"] = dims_json(p.brick.lo);
    b["owned_hi"] = dims_json(p.brick.hi);
    b["read_lo"] = dims_json(p.brick.read_lo);
    b["read_hi"] = dims_json(p.brick.read_hi);
    b["bytes_read"] = p.bytes_read;
    b["whole_file"] = p.whole_file;
    b["read_ms"] = p.read_ms;
    b["render_ms"] = p.render_ms;
    b["share_bytes"] = p.share_bytes;
    list.push_back(b);
  }
  j["bricks"] = list;
  j["visibility_order"] = order;
  j["composite_ms"] = composite_ms;
  j["brick_termination"] = chained ? "across" : "independent";
  return j;
}

std::optional<Frame> render_over_ranks(Transport& t, const Spec& spec, const RenderOptions& options, BrickRun* run,
                                       bool chained) {
  const int rank = t.rank(), size = t.size();
  if (chained) {
    const Plan plan = make_plan(spec, options, GridKind::Regular);
    if (!plan.early_termination || spec.optical_model != OpticalModel::EmissionAbsorption)
      throw Error(ErrorKind::Usage, "--brick-termination across: expected front-to-back emission-absorption with "
                                    "reconstruction.termination < 1 (without early termination the bricks render at "
                                    "once and composite to the same frame: use independent)");
  }
  // The whole grid, from the file's header (or the generator's volume, made whole and cut).
  GridGeometry whole;
  Volume generated;
  const VolumeSpec& vs = spec.scene.volume;
  if (vs.source == VolumeSource::File) {
    const data::VolumeFileInfo info = data::inspect_volume_file(vs.file);
    whole.dims = info.dims;
    whole.spacing = info.spacing;
    whole.origin = info.origin;
  } else {
    generated = data::make_volume(vs);
    whole = generated.geometry();
  }
  const bricks::Split split = bricks::split(whole.dims, size, bricks::ghost_layers(spec));
  const bricks::Brick& brick = split.bricks[std::size_t(rank)];

  BrickRun::Part mine;
  mine.rank = rank;
  mine.brick = brick;
  auto start = Clock::now();
  Volume volume;
  if (vs.source == VolumeSource::File) {
    data::ReadBox box{brick.read_lo, brick.read_hi};
    volume = data::read_volume(vs.file, box);
    mine.bytes_read = box.bytes_read;
    mine.whole_file = box.whole_file;
    if (volume.grid() != GridKind::Regular || volume.spacing() != whole.spacing ||
        volume.origin()[0] != whole.coordinate(0, brick.read_lo[0]) ||
        volume.origin()[1] != whole.coordinate(1, brick.read_lo[1]) ||
        volume.origin()[2] != whole.coordinate(2, brick.read_lo[2]))
      throw Error(ErrorKind::Input, vs.file.path + ": its header and its samples place the grid differently "
                                                   "(expected a regular grid for a brick-parallel render)");
  } else {
    volume = crop(generated, brick.read_lo, brick.read_hi);
    generated = Volume();
  }
  mine.read_ms = ms_since(start);

  // Every brick shades with the whole volume's value range.
  ValueRange range = volume.range();
  if (rank != 0) {
    t.send(0, kRange, range_bytes(range));
    int from = 0, tag = 0;
    const std::string reply = t.receive(from, tag);
    if (tag != kWholeRange) throw Error(ErrorKind::Internal, "brick-parallel render: unexpected message " + std::to_string(tag));
    range = range_of(reply);
  } else {
    for (int i = 1; i < size; ++i) {
      int from = 0, tag = 0;
      const std::string message = t.receive(from, tag);
      if (tag != kRange) throw Error(ErrorKind::Internal, "brick-parallel render: unexpected message " + std::to_string(tag));
      const ValueRange r = range_of(message);
      range.min = std::min(range.min, r.min);
      range.max = std::max(range.max, r.max);
    }
    for (int i = 1; i < size; ++i) t.send(i, kWholeRange, range_bytes(range));
  }

  // Chained, a rank waits for the composite of the ranks in front (rank 0 keeps the shares
  // that arrive meanwhile) and passes its own on.
  const std::vector<int> order = bricks::visibility_order(split, spec, whole);
  const auto place = std::size_t(std::find(order.begin(), order.end(), rank) - order.begin());
  std::vector<std::pair<int, std::string>> early_shares;
  Image front;
  if (chained && place > 0) {
    while (true) {
      int from = 0, tag = 0;
      std::string message = t.receive(from, tag);
      if (tag == kShare && rank == 0) {
        early_shares.emplace_back(from, std::move(message));
        continue;
      }
      if (tag != kFront || from != order[place - 1])
        throw Error(ErrorKind::Internal, "brick-parallel render: unexpected message " + std::to_string(tag));
      front = Image(spec.image.width, spec.image.height);
      if (message.size() != front.pixel_count() * sizeof(Rgba))
        throw Error(ErrorKind::Internal, "brick-parallel render: a front image of the wrong size");
      std::memcpy(front.pixels().data(), message.data(), message.size());
      break;
    }
  }
  start = Clock::now();
  Frame share = bricks::render_share(spec, volume, brick, whole, range, options,
                                     chained && place > 0 ? &front : nullptr);
  mine.render_ms = ms_since(start);
  volume = Volume();  // the brick is no longer needed
  if (chained && place + 1 < order.size())
    t.send(order[place + 1], kFront,
           std::string_view(reinterpret_cast<const char*>(share.image.pixels().data()),
                            share.image.pixel_count() * sizeof(Rgba)));
  if (rank != 0) {
    t.send(0, kShare, pack_fields({account_text(mine), bricks::pack_share(share)}));
    return std::nullopt;
  }

  start = Clock::now();
  std::vector<Frame> shares(static_cast<std::size_t>(size));
  std::vector<BrickRun::Part> parts(static_cast<std::size_t>(size));
  parts[0] = mine;
  shares[0] = std::move(share);
  for (int i = 1; i < size; ++i) {
    int from = 0, tag = 0;
    std::string message;
    if (!early_shares.empty()) {
      from = early_shares.back().first;
      tag = kShare;
      message = std::move(early_shares.back().second);
      early_shares.pop_back();
    } else {
      message = t.receive(from, tag);
    }
    if (tag != kShare || from < 1 || from >= size)
      throw Error(ErrorKind::Internal, "brick-parallel render: unexpected message " + std::to_string(tag));
    const std::vector<std::string> fields = unpack_fields(message);
    if (fields.size() != 2) throw Error(ErrorKind::Internal, "brick-parallel render: a bad share message");
    BrickRun::Part& p = parts[std::size_t(from)];
    p.rank = from;
    p.brick = split.bricks[std::size_t(from)];
    read_account(fields[0], p);
    p.share_bytes = fields[1].size();
    shares[std::size_t(from)] = bricks::unpack_share(fields[1], spec.image.width, spec.image.height);
  }
  parts[0].share_bytes = 0;
  std::vector<Frame> in_order;
  for (int i : order) in_order.push_back(std::move(shares[std::size_t(i)]));
  Frame frame = bricks::composite(spec, std::move(in_order), options, chained);
  if (run) {
    run->ranks = size;
    run->chained = chained;
    run->parts = std::move(parts);
    run->order = order;
    run->composite_ms = ms_since(start);
  }
  return frame;
}

}  // namespace dvrdiff::workflow
