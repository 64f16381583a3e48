// Sample records as an OpenEXR deep scanline image: one deep sample per SampleRecord, with
// the standard channels Z (t0), ZBack (t1), R, G, B, A (alpha) and dvrdiff's own per-sample
// channels scalar, alpha_raw, accumulated_alpha and source. Layout: docs/file-formats.md.
#pragma once

#include <filesystem>
#include <string>

#include "model/sample_records.hpp"
#include "io/exr.hpp"

namespace dvrdiff::io {

// Writes `records` atomically, ZIPS-compressed, a band of scanlines at a time (so the
// per-pixel pointer tables stay small); every field of every record is kept bit for bit.
// `spec_json` goes into "dvrdiff/spec" unless empty, `version` into "dvrdiff/version"
// unless null or empty. Throws an Output error naming `path`; nothing is left behind then.
void write_deep_exr(const SampleRecords& records, const std::filesystem::path& path,
                    const std::string& spec_json, const char* version = writer_version());

// A deep EXR as read back.
struct DeepExr {
  SampleRecords records;  // pixels row-major, records in file order (front to back)
  std::string spec_json;  // empty when the file has no "dvrdiff/spec" attribute
};

// Reads a deep scanline EXR; files we wrote read back bit for bit. Channels a foreign file
// lacks are filled per sample: Z = 0, ZBack = Z, R = G = B = 0, A = 1, scalar = NaN,
// alpha_raw = A, accumulated_alpha = running "over" of A in file order, source = kNoSource.
// A data window not at the origin is moved there. Throws an Input error naming `path`.
DeepExr read_deep_exr(const std::filesystem::path& path);

}  // namespace dvrdiff::io
