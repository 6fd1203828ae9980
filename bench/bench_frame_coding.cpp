// bench_frame_coding FILE.fvol: what the quantised formats' function streams cost, against zstd
// on the same symbols. For every frame of a file of format 3 or later it takes the quantisation
// codes the stream holds (codec/function_coding function_symbols) and codes them several ways:
// the adaptive range coder with fresh models per frame (formats 3–5), with the models carried
// through each group of frames and chosen by λ (format 6), and with one model for the whole file;
// zstd -19 per frame of the columns as zig-zag varints (random access kept), and zstd -19 of all
// frames' columns at once (no random access: a lower bound for zstd). It also prints each
// column's order-0 entropy over the file (bits per function) and what the container spends
// around the streams. One line per coder, then a one-line summary.
#include <fmt/format.h>
#include <zstd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "funcvol/codec/frame_bytes.h"
#include "funcvol/codec/function_coding.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"

using namespace funcvol;

namespace {

void varint(std::vector<std::uint8_t>& out, std::int64_t v) {
  std::uint64_t z = (std::uint64_t(v) << 1) ^ std::uint64_t(v >> 63);  // zig-zag
  while (z >= 0x80) {
    out.push_back(std::uint8_t(z | 0x80));
    z >>= 7;
  }
  out.push_back(std::uint8_t(z));
}

std::size_t zstd_size(const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(in.size()));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 19);
  if (ZSTD_isError(n)) throw Error(std::string("zstd: ") + ZSTD_getErrorName(n));
  return n;
}

// The columns of `rows` one after another, as varints (the layout zstd does best on).
std::vector<std::uint8_t> columns(const std::vector<SymbolRow>& rows, bool rotated) {
  std::vector<std::uint8_t> out;
  for (int c = 0; c < kSymbolColumns; ++c) {
    if (!rotated && c >= 4 && c < 7) continue;
    for (const SymbolRow& r : rows)
      if (c == 0 || r[0] != 0) varint(out, r[std::size_t(c)]);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bench_frame_coding FILE.fvol (format version 3 or later)\n");
    return 2;
  }
  try {
    ContainerReader reader(argv[1]);
    if (reader.format_version() < 3)
      throw Error(std::string(argv[1]) + ": format version " +
                  std::to_string(reader.format_version()) +
                  ", not 3 or later (nothing is quantised)");
    const bool rotated = reader.info().settings.basis == Basis::Oriented;
    std::uint64_t functions = 0, range = 0, range_group = 0, zstd_frames = 0, frame_bytes = 0;
    std::vector<SymbolRow> all;
    FrameContext group;  // format 6: models carried frame to frame, fresh at each I-frame
    for (std::size_t t = 0; t < reader.frame_count(); ++t) {
      const Frame f = reader.read_frame(t);
      frame_bytes += reader.frame_bytes(t);
      if (f.type == FrameType::I) group = FrameContext{};
      // The change stream comes first and moves the group's models too (not counted here).
      if (f.mode == Mode::Update) (void)encode_changes(f.changes, f.base, rotated, &group.models);
      if (f.functions.empty()) continue;
      const Quantiser q(f.budget, quant_rules_for(reader.info().settings));
      const std::vector<SymbolRow> rows = function_symbols(f.functions, q);
      functions += rows.size();
      range += encode_functions(f.functions, q).size();
      range_group += encode_functions(f.functions, q, &group.models).size();
      zstd_frames += zstd_size(columns(rows, rotated));
      all.insert(all.end(), rows.begin(), rows.end());
    }
    const std::uint64_t zstd_file = all.empty() ? 0 : zstd_size(columns(all, rotated));
    // The same coder with its models carried over every frame (no random access): what the
    // per-frame streams pay for learning their models from scratch.
    const std::uint64_t range_file = encode_symbols(all, rotated).size();
    const double n = double(std::max<std::uint64_t>(functions, 1));
    const std::uint64_t stored = reader.format_version() >= 6 ? range_group : range;  // the file's
    const std::uint64_t raw = functions * (rotated ? 44 : 28);
    std::printf("%s: %zu frames, %llu functions, %s basis, file %llu bytes\n", argv[1],
                reader.frame_count(), (unsigned long long)functions, rotated ? "oriented" : "axis",
                (unsigned long long)reader.file_size());
    auto line = [&](const char* name, std::uint64_t bytes) {
      std::printf("  %-34s %9llu bytes  %6.2f B/function\n", name, (unsigned long long)bytes,
                  double(bytes) / n);
    };
    line("float32 (formats 1-2)", raw);
    line("range coder, per frame (format 3-5)", range);
    line("range coder, per group (format 6)", range_group);
    line("range coder, one stream for the file", range_file);
    line("zstd -19 varint columns, per frame", zstd_frames);
    line("zstd -19 varint columns, whole file", zstd_file);
    static const char* kNames[kSymbolColumns] = {"lambda", "lnsigma1", "lnsigma2", "lnsigma3",
                                                 "rot1",   "rot2",     "rot3",     "mu_x",
                                                 "mu_y",   "mu_z"};
    std::printf("  order-0 entropy over the file, bits per function:");
    double total_bits = 0;
    for (int c = 0; c < kSymbolColumns; ++c) {
      if (!rotated && c >= 4 && c < 7) continue;
      std::map<std::int64_t, std::uint64_t> hist;
      std::uint64_t count = 0;
      for (const SymbolRow& r : all)
        if (c == 0 || r[0] != 0) ++hist[r[std::size_t(c)]], ++count;
      double bits = 0;
      for (const auto& [v, k] : hist) bits -= double(k) * std::log2(double(k) / double(count));
      std::printf(" %s %.2f", kNames[c], bits / n);
      total_bits += bits;
    }
    std::printf(" (sum %.2f B)\n", total_bits / 8 / n);
    std::printf(
        "  container around the function streams: %llu bytes (%.1f per frame: FRAM headers, "
        "change streams, framing, INDX, META)\n",
        (unsigned long long)(reader.file_size() - stored),
        double(reader.file_size() - stored) /
            double(std::max<std::size_t>(1, reader.frame_count())));
    std::printf(
        "frame_coding: functions=%llu range=%.2f range_group=%.2f zstd_frame=%.2f "
        "zstd_file=%.2f B/function frames_bytes=%llu file=%llu\n",
        (unsigned long long)functions, double(range) / n, double(range_group) / n,
        double(zstd_frames) / n, double(zstd_file) / n, (unsigned long long)frame_bytes,
        (unsigned long long)reader.file_size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_frame_coding: %s\n", e.what());
    return 1;
  }
  return 0;
}
