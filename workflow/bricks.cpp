#include "workflow/bricks.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <sstream>

#include "base/error.hpp"
#include "data/generators.hpp"
#include "data/volume_file.hpp"

namespace dvrdiff::workflow {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The messages of a brick-parallel render: each rank's value range to rank 0, the whole
// range back, then each rank's share (its account and the share's bytes).
enum Tag : int { kRange = 21, kWholeRange = 22, kShare = 23, kFront = 24, kBand = 25 };

// The messages of one rank, taken by tag (and sender): those that arrive before they are
// wanted wait here. Receiving whatever arrives while waiting also lets any rank blocked in a
// send to this one go on.
class Inbox {
 public:
  explicit Inbox(Transport& t) : t_(t) {}
  // The next message with `tag` from `from` (-1: any rank; `sender` says which).
  std::string take(int tag, int from = -1, int* sender = nullptr) {
    for (auto it = held_.begin(); it != held_.end(); ++it)
      if (it->tag == tag && (from < 0 || it->from == from)) {
        if (sender) *sender = it->from;
        std::string bytes = std::move(it->bytes);
        held_.erase(it);
        return bytes;
      }
    while (true) {
      Held m;
      m.bytes = t_.receive(m.from, m.tag);
      if (m.tag < kRange || m.tag > kBand)
        throw Error(ErrorKind::Internal, "brick-parallel render: unexpected message " + std::to_string(m.tag));
      if (m.tag == tag && (from < 0 || m.from == from)) {
        if (sender) *sender = m.from;
        return std::move(m.bytes);
      }
      held_.push_back(std::move(m));
    }
  }

 private:
  struct Held {
    int from = 0, tag = 0;
    std::string bytes;
  };
  Transport& t_;
  std::vector<Held> held_;
};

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
  s << p.bytes_read << ' ' << (p.whole_file ? 1 : 0) << ' ' << p.read_ms << ' ' << p.render_ms << ' ' << p.wait_ms;
  return s.str();
}
void read_account(const std::string& text, BrickRun::Part& p) {
  std::istringstream s(text);
  int whole = 0;
  s >> p.bytes_read >> whole >> p.read_ms >> p.render_ms >> p.wait_ms;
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
    b["wait_ms"] = p.wait_ms;
    b["share_bytes"] = p.share_bytes;
    list.push_back(b);
  }
  j["bricks"] = list;
  j["visibility_order"] = order;
  j["composite_ms"] = composite_ms;
  j["brick_termination"] = chained ? "across" : "independent";
  j["compositing"] = radix_rounds.empty() ? "rank 0" : "radix-k";
  j["radix_rounds"] = radix_rounds;
  return j;
}

std::optional<Frame> render_over_ranks(Transport& t, const Spec& spec, const RenderOptions& options, int radix, BrickRun* run,
                                       bool chained) {
  const int rank = t.rank(), size = t.size();
  if (chained) {
    if (spec.color_lighting.direction != CompositingDirection::FrontToBack ||
        spec.optical_model != OpticalModel::EmissionAbsorption)
      throw Error(ErrorKind::Usage, "--brick-termination across: expected front-to-back emission-absorption "
                                    "(each rank continues the rays of the ranks in front)");
  } else {
    bricks::check_independent(spec);
  }
  // The whole grid, from the file's header or the generator's parameters.
  const VolumeSpec& vs = spec.scene.volume;
  const GridGeometry whole = data::volume_grid(vs);
  const bricks::Split split = bricks::split(whole.dims, size, bricks::ghost_layers(spec), bricks::split_axis(spec, whole));
  const bricks::Brick& brick = split.bricks[std::size_t(rank)];

  BrickRun::Part mine;
  mine.rank = rank;
  mine.brick = brick;
  auto start = Clock::now();
  // Only the brick's grid points: read (by byte ranges where the file allows) or generated.
  data::ReadBox box{brick.read_lo, brick.read_hi};
  Volume volume = data::make_volume(vs, box);
  mine.bytes_read = box.bytes_read;
  mine.whole_file = box.whole_file;
  if (volume.grid() != GridKind::Regular || volume.spacing() != whole.spacing ||
      volume.origin()[0] != whole.coordinate(0, brick.read_lo[0]) ||
      volume.origin()[1] != whole.coordinate(1, brick.read_lo[1]) ||
      volume.origin()[2] != whole.coordinate(2, brick.read_lo[2]))
    throw Error(ErrorKind::Input, (vs.source == VolumeSource::File ? vs.file.path : std::string("scene.volume")) +
                                      ": its header and its samples place the grid differently (expected a "
                                      "regular grid for a brick-parallel render)");
  mine.read_ms = ms_since(start);

  // Every brick shades with the whole volume's value range.
  Inbox inbox(t);
  ValueRange range = volume.range();
  if (rank != 0) {
    t.send(0, kRange, range_bytes(range));
    range = range_of(inbox.take(kWholeRange, 0));
  } else {
    for (int i = 1; i < size; ++i) {
      const ValueRange r = range_of(inbox.take(kRange));
      range.min = std::min(range.min, r.min);
      range.max = std::max(range.max, r.max);
    }
    for (int i = 1; i < size; ++i) t.send(i, kWholeRange, range_bytes(range));
  }

  // Chained, a rank waits for the composite of the ranks in front and passes its own on.
  const std::vector<int> order = bricks::visibility_order(split, spec, whole);
  const auto place = std::size_t(std::find(order.begin(), order.end(), rank) - order.begin());
  const int w = spec.image.width, h = spec.image.height;
  const std::size_t image_bytes = std::size_t(w) * std::size_t(h) * sizeof(Rgba);
  // (The brick is set up first, meanwhile.)
  Image front;
  std::function<const Image*()> wait_for_front;
  if (chained && place > 0)
    wait_for_front = [&]() -> const Image* {
      const auto waiting = Clock::now();
      const std::string message = inbox.take(kFront, order[place - 1]);
      mine.wait_ms = ms_since(waiting);
      if (message.size() != image_bytes) throw Error(ErrorKind::Internal, "brick-parallel render: a bad front image");
      front = Image(w, h);
      std::memcpy(front.pixels().data(), message.data(), message.size());
      return &front;
    };
  start = Clock::now();
  Frame share = bricks::render_share(spec, volume, brick, whole, range, options, std::move(wait_for_front));
  mine.render_ms = ms_since(start) - mine.wait_ms;
  volume = Volume();  // the brick is no longer needed
  if (chained && place + 1 < order.size())
    t.send(order[place + 1], kFront,
           std::string_view(reinterpret_cast<const char*>(share.image.pixels().data()), image_bytes));

  // Records (rank 0 writes them all) and the chain's last image go to rank 0 whole;
  // otherwise the image is composited over the ranks by radix-k (bricks::radix_rounds), and
  // only each rank's final part goes to rank 0.
  const bool by_parts = !chained && !share.records && size > 1;
  const std::size_t pixels = std::size_t(w) * std::size_t(h);
  const std::vector<int> rounds = by_parts ? bricks::radix_rounds(size, radix) : std::vector<int>{};
  std::string my_part;
  if (by_parts) {
    std::vector<Rgba> held = std::move(share.image.pixels());  // the part this rank holds
    share.image = Image();  // sent part by part
    for (std::size_t i = 0; i < rounds.size(); ++i) {
      const int k = rounds[i], digit = bricks::radix_digit(rounds, int(place), i);
      const std::size_t part = bricks::radix_part(rounds, int(place), i, pixels).first;
      auto piece = [&](int d) {  // piece d of the part held, as bytes
        const int member = bricks::radix_member(rounds, int(place), i, d);
        const auto [first, count] = bricks::radix_part(rounds, member, i + 1, pixels);
        return std::string_view(reinterpret_cast<const char*>(held.data() + (first - part)), count * sizeof(Rgba));
      };
      const std::size_t count = piece(digit).size() / sizeof(Rgba);
      std::vector<std::vector<Rgba>> pieces(static_cast<std::size_t>(k));
      auto keep = [&](int d, std::string_view bytes) {
        if (bytes.size() != count * sizeof(Rgba))
          throw Error(ErrorKind::Internal, "brick-parallel render: a piece of the wrong size");
        pieces[std::size_t(d)].resize(count);
        if (count > 0) std::memcpy(pieces[std::size_t(d)].data(), bytes.data(), bytes.size());
      };
      keep(digit, piece(digit));
      // Pairwise exchanges in the group, paired by XOR of the digits, the lower digit of a
      // pair sending first, so that blocking sends never wait on each other.
      int steps = 1;
      while (steps < k) steps *= 2;
      for (int j = 1; j < steps; ++j) {
        const int other = digit ^ j;
        if (other >= k) continue;
        const int partner = order[std::size_t(bricks::radix_member(rounds, int(place), i, other))];
        if (digit < other) {
          t.send(partner, kBand, piece(other));
          keep(other, inbox.take(kBand, partner));
        } else {
          keep(other, inbox.take(kBand, partner));
          t.send(partner, kBand, piece(other));
        }
      }
      std::vector<const Rgba*> in_order;  // digit order: front to back
      for (const auto& p : pieces) in_order.push_back(p.data());
      std::vector<Rgba> composited(count);
      bricks::composite_pixels(spec, options, in_order, count, composited.data());
      held = std::move(composited);
    }
    if (!held.empty()) my_part.assign(reinterpret_cast<const char*>(held.data()), held.size() * sizeof(Rgba));
  }
  if (rank != 0) {
    t.send(0, kShare, pack_fields({account_text(mine), bricks::pack_share(share), my_part}));
    return std::nullopt;
  }

  start = Clock::now();
  std::vector<Frame> shares(static_cast<std::size_t>(size));
  std::vector<BrickRun::Part> parts(static_cast<std::size_t>(size));
  std::vector<std::string> final_parts(static_cast<std::size_t>(size));
  parts[0] = mine;
  shares[0] = std::move(share);
  final_parts[0] = std::move(my_part);
  // The records of every brick meet here: the limit of one frame's records holds for them
  // all, counted as the shares arrive (the composited frame copies them once more).
  std::uint64_t record_bytes = 0;
  auto charge = [&](const Frame& f) {
    if (!f.records) return;
    record_bytes += f.records->total() * sizeof(SampleRecord);
    if (options.max_record_bytes > 0 && 2 * record_bytes > options.max_record_bytes)
      throw RecordLimitError(ErrorKind::Input,
                             "sample records need more than the limit of " + format_bytes(options.max_record_bytes) +
                                 ": " + format_bytes(record_bytes) + " from the bricks gathered on rank 0 so far, "
                                 "and as much again for the frame");
  };
  charge(shares[0]);
  for (int i = 1; i < size; ++i) {
    int from = -1;
    const std::string message = inbox.take(kShare, -1, &from);
    const std::vector<std::string> fields = unpack_fields(message);
    if (fields.size() != 3 || from < 1 || from >= size)
      throw Error(ErrorKind::Internal, "brick-parallel render: a bad share message");
    BrickRun::Part& p = parts[std::size_t(from)];
    p.rank = from;
    p.brick = split.bricks[std::size_t(from)];
    read_account(fields[0], p);
    p.share_bytes = fields[1].size() + fields[2].size();
    shares[std::size_t(from)] = bricks::unpack_share(fields[1], w, h);
    charge(shares[std::size_t(from)]);
    final_parts[std::size_t(from)] = fields[2];
  }
  std::vector<Frame> in_order;
  for (int i : order) in_order.push_back(std::move(shares[std::size_t(i)]));
  Frame frame;
  if (by_parts) {
    frame.stats = bricks::combine_stats(in_order);
    frame.image = Image(w, h);
    for (std::size_t p = 0; p < order.size(); ++p) {
      const std::string& bytes = final_parts[std::size_t(order[p])];
      const auto [first, count] = bricks::radix_part(rounds, int(p), rounds.size(), pixels);
      if (bytes.size() != count * sizeof(Rgba))
        throw Error(ErrorKind::Internal, "brick-parallel render: a composited part of the wrong size");
      if (count > 0) std::memcpy(frame.image.pixels().data() + first, bytes.data(), bytes.size());
    }
  } else {
    frame = bricks::composite(spec, std::move(in_order), options, chained);
  }
  if (run) {
    run->ranks = size;
    run->chained = chained;
    run->radix_rounds = rounds;
    run->parts = std::move(parts);
    run->order = order;
    run->composite_ms = ms_since(start);
  }
  return frame;
}

}  // namespace dvrdiff::workflow
