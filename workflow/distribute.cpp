#include "workflow/distribute.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <system_error>

#include "base/atomic_file.hpp"
#include "base/error.hpp"

namespace dvrdiff::workflow {
namespace {

namespace fs = std::filesystem;

// The messages of run_items: rank 0 sends an item (its index as text) or "stop"; a worker
// answers with the result (index, result) or an error (kind, message).
enum Tag : int { kItem = 1, kStop = 2, kResult = 3, kFailed = 4 };

void put_size(std::string& out, std::uint64_t n) {
  for (int b = 0; b < 8; ++b) out += char((n >> (8 * b)) & 0xff);
}

std::uint64_t get_size(std::string_view in, std::size_t& at) {
  if (at > in.size() || in.size() - at < 8) throw Error(ErrorKind::Internal, "distributed run: a truncated message");
  std::uint64_t n = 0;
  for (int b = 0; b < 8; ++b) n |= std::uint64_t(static_cast<unsigned char>(in[at + std::size_t(b)])) << (8 * b);
  at += 8;
  return n;
}

void worker(Transport& t, const std::function<std::string(std::size_t)>& work) {
  while (true) {
    int from = 0, tag = 0;
    const std::string message = t.receive(from, tag);
    if (tag == kStop) return;
    if (tag != kItem) throw Error(ErrorKind::Internal, "distributed run: unexpected message " + std::to_string(tag));
    const std::size_t item = std::stoul(message);
    std::string reply;
    try {
      reply = pack_fields({message, work(item)});
    } catch (const Error& e) {
      t.send(0, kFailed, pack_fields({std::to_string(static_cast<int>(e.kind())), e.what()}));
      continue;  // rank 0 answers with stop
    }
    t.send(0, kResult, reply);
  }
}

void scheduler(Transport& t, const std::vector<std::size_t>& order,
               const std::function<void(std::size_t, std::string)>& done) {
  std::size_t next = 0, busy = 0;
  auto hand_out = [&](int to) {
    if (next < order.size()) {
      t.send(to, kItem, std::to_string(order[next++]));
      ++busy;
    } else {
      t.send(to, kStop, "");
    }
  };
  for (int r = 1; r < t.size(); ++r) hand_out(r);
  bool failed = false;
  ErrorKind kind = ErrorKind::Internal;
  std::string what;
  while (busy > 0) {
    int from = 0, tag = 0;
    const std::string message = t.receive(from, tag);
    --busy;
    const std::vector<std::string> fields = unpack_fields(message);
    if (tag == kFailed) {
      if (!failed) {
        failed = true;
        kind = static_cast<ErrorKind>(std::stoi(fields.at(0)));
        what = fields.at(1);
      }
    } else if (tag == kResult && !failed) {
      try {
        done(std::stoul(fields.at(0)), fields.at(1));
      } catch (const Error& e) {  // the other ranks are stopped first, then it is thrown
        failed = true;
        kind = e.kind();
        what = e.what();
      }
    }
    if (failed) {
      t.send(from, kStop, "");  // no more work after a failure
    } else {
      hand_out(from);
    }
  }
  if (failed) throw Error(kind, what);
}

}  // namespace

void run_items(Transport* transport, const std::vector<std::size_t>& order,
               const std::function<std::string(std::size_t)>& work,
               const std::function<void(std::size_t, std::string)>& done) {
  if (!transport || transport->size() <= 1) {
    for (const std::size_t i : order) done(i, work(i));
    return;
  }
  if (transport->rank() == 0)
    scheduler(*transport, order, done);
  else
    worker(*transport, work);
}

std::string pack_fields(const std::vector<std::string>& fields) {
  std::string out;
  put_size(out, fields.size());
  for (const std::string& f : fields) {
    put_size(out, f.size());
    out += f;
  }
  return out;
}

std::vector<std::string> unpack_fields(std::string_view packed) {
  std::size_t at = 0;
  const std::uint64_t n = get_size(packed, at);
  std::vector<std::string> out;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t size = get_size(packed, at);
    if (size > packed.size() - at) throw Error(ErrorKind::Internal, "distributed run: a truncated message");
    out.emplace_back(packed.substr(at, size));
    at += size;
  }
  return out;
}

std::string pack_tree(const fs::path& root) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) names.push_back(e.path().lexically_relative(root).generic_string());
  std::sort(names.begin(), names.end());
  std::vector<std::string> fields;
  for (const std::string& name : names) {
    std::ifstream in(root / name, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in && !in.eof()) throw Error(ErrorKind::Output, (root / name).string() + ": cannot be read back");
    fields.push_back(name);
    fields.push_back(bytes.str());
  }
  return pack_fields(fields);
}

void unpack_tree(std::string_view packed, const fs::path& root) {
  const std::vector<std::string> fields = unpack_fields(packed);
  for (std::size_t i = 0; i + 1 < fields.size(); i += 2) {
    const fs::path name = fs::path(fields[i]).lexically_normal();
    if (name.empty() || name.is_absolute() || *name.begin() == "..")
      throw Error(ErrorKind::Internal, "distributed run: a result names the file \"" + fields[i] + "\"");
    std::error_code ec;
    fs::create_directories((root / name).parent_path(), ec);
    if (ec) throw Error(ErrorKind::Output, (root / name).parent_path().string() + ": cannot create the folder (" +
                                               ec.message() + ")");
    write_file_atomically(root / name, fields[i + 1]);
  }
}

}  // namespace dvrdiff::workflow
