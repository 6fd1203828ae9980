#include "funcvol/codec/code_economy.h"

#include <fmt/format.h>

#include <bit>
#include <cstring>

#include "funcvol/codec/function_coding.h"

namespace funcvol {

int estimated_bits(std::int64_t v) {
  if (v == 0) return 1;
  const std::uint64_t m = v < 0 ? std::uint64_t(-(v + 1)) + 1 : std::uint64_t(v);
  return 2 * int(std::bit_width(m)) + 1;
}

std::string CodeEconomyReport::summary() const {
  return fmt::format(
      "code economy: {} of {} functions moved, {} tries, ~{} → ~{} bits (~{} saved "
      "by the moves' own estimates)",
      changed, functions, tries, bits_before, bits_after, bits_saved);
}

namespace {

int row_bits(const SymbolRow& row, bool rotated) {
  int bits = 0;
  for (int c = 0; c < kSymbolColumns; ++c)
    if (rotated || c < 4 || c > 6) bits += estimated_bits(row[std::size_t(c)]);
  return bits;
}

std::int64_t stream_bits(std::span<const Gaussian> functions, const Quantiser& q) {
  std::int64_t bits = 0;
  for (const SymbolRow& row : function_symbols(functions, q)) bits += row_bits(row, q.rotated());
  return bits;
}

bool same(const Gaussian& a, const Gaussian& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

CodeEconomyReport economise_codes(std::span<Gaussian> functions, const Quantiser& q, Fitter& fitter,
                                  double rate) {
  CodeEconomyReport report;
  report.functions = std::uint32_t(functions.size());
  report.bits_before = report.bits_after = stream_bits(functions, q);
  if (!fitter.converged()) return report;
  const bool rotated = q.rotated();
  const double per_bit = rate * double(q.budget()) * double(q.budget());  // Σ r² per bit saved
  // The bits of function i's row and of the next one's, with g in place of function i.
  auto bits_with = [&](std::size_t i, const Gaussian& g) {
    const Gaussian* prev = i > 0 ? &functions[i - 1] : nullptr;
    int bits = row_bits(function_row(prev, g, q), rotated);
    if (i + 1 < functions.size()) bits += row_bits(function_row(&g, functions[i + 1], q), rotated);
    return bits;
  };
  for (std::size_t i = 0; i < functions.size(); ++i) {
    const Gaussian* prev = i > 0 ? &functions[i - 1] : nullptr;
    Gaussian& g = functions[i];
    const Gaussian original = g;
    int bits = bits_with(i, g);
    for (int column = 1; column < kSymbolColumns; ++column) {
      if (!rotated && column >= 4 && column <= 6) continue;
      const SymbolRow row = function_row(prev, g, q);
      const std::int64_t v = row[std::size_t(column)];
      if (v == 0) continue;
      const std::int64_t sign = v < 0 ? -1 : 1;
      const std::int64_t targets[3] = {0, v / 2, v - sign};
      std::int64_t last = v;
      for (const std::int64_t target : targets) {
        if (target == last) continue;  // (v = ±1: 0 once; v = ±2: 0, then ±1 once)
        last = target;
        SymbolRow moved = row;
        moved[std::size_t(column)] = target;
        Gaussian candidate = function_of_row(prev, moved, q);
        if (column <= 6) {
          // A new σ or rotation: keep μ (and with a new σ the rotation) where it was, on the
          // steps the new shape sets (version 8 codes a rotated μ on the function's own axes).
          for (int a = 0; a < 3; ++a) candidate.center[a] = g.center[a];
          if (column <= 3) candidate.rotation = g.rotation;
          candidate = q.snap(candidate);
        }
        if (!same(q.snap(candidate), candidate)) continue;  // not a code the stream can hold
        const int candidate_bits = bits_with(i, candidate);
        if (candidate_bits >= bits) continue;
        ++report.tries;
        if (!fitter.try_swap(g, candidate, per_bit * (bits - candidate_bits))) continue;
        report.bits_saved += bits - candidate_bits;
        g = candidate;
        bits = candidate_bits;
        break;
      }
    }
    if (!same(g, original)) ++report.changed;
  }
  report.bits_after = stream_bits(functions, q);
  return report;
}

}  // namespace funcvol
