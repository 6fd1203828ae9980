#include "funcvol/codec/function_coding.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "funcvol/codec/range_coder.h"
#include "funcvol/core/error.h"
#include "funcvol/core/size_limits.h"

namespace funcvol {

namespace {

std::uint64_t spread_bits(std::uint32_t v) {  // 10 bits → every third bit of 30
  std::uint64_t x = v & 0x3FF;
  x = (x | (x << 16)) & 0x30000FF;
  x = (x | (x << 8)) & 0x300F00F;
  x = (x | (x << 4)) & 0x30C30C3;
  x = (x | (x << 2)) & 0x9249249;
  return x;
}

std::uint64_t morton_key(const Gaussian& g) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double u = std::clamp((double(g.center[a]) + 0.5) / 2.0, 0.0, 1.0);
    key |= spread_bits(std::uint32_t(u * 1023.0)) << a;
  }
  return key;
}

// The state the predictions carry from function to function (fresh in every frame).
struct Prediction {
  double prev_log_sigma1 = 0;       // ln σ₁ of the previous function (0 before the first)
  Vec3 prev_centre{0.5, 0.5, 0.5};  // μ of the previous function
};

// The models a stream codes with: the caller's (version 6) or fresh ones.
struct ModelsInUse {
  explicit ModelsInUse(StreamModels* carried) : m(carried ? carried : &own.emplace()) {}
  ModelsInUse(const ModelsInUse&) = delete;
  ModelsInUse& operator=(const ModelsInUse&) = delete;
  std::optional<StreamModels> own;
  StreamModels* m;
};

// The encoder clamps μ to [−4, 4] (core/quantiser); a decoded centre beyond twice that is corrupt.
constexpr float kCentreBound = 8;

std::int64_t predict(double value, double step) {
  return std::int64_t(std::nearbyint(value / step));
}

// The centre codes predicted from the point m for a function of λ code magnitude abs_lambda
// and shape (σ, rotation) as decoded (docs/FORMAT.md "Function stream", item 4).
std::array<std::int64_t, 3> predict_centre(Vec3 m, double abs_lambda, const Gaussian& shape,
                                           const Quantiser& q) {
  const Vec3 k = q.centre_in_steps(m, abs_lambda, shape);
  return {std::int64_t(std::nearbyint(k.x)), std::int64_t(std::nearbyint(k.y)),
          std::int64_t(std::nearbyint(k.z))};
}

// A prediction from a function of another frame, whose value may be far off this frame's grid:
// the quotient must stay a code (a corrupt or extreme budget must not overflow the integer).
std::int64_t predict_from(double value, double step, const std::string& context, const char* what) {
  const double k = std::nearbyint(value / step);
  if (!(std::abs(k) <= double(Quantiser::kMaxCode)))
    throw Error(fmt::format("{}: {} of the changed function is {} steps away ({} / {})", context,
                            what, k, value, step));
  return std::int64_t(k);
}

// predict_from for the centre codes (as predict_centre).
std::array<std::int64_t, 3> predict_centre_from(Vec3 m, double abs_lambda, const Gaussian& shape,
                                                const Quantiser& q, const std::string& context) {
  const Vec3 k = q.centre_in_steps(m, abs_lambda, shape);
  std::array<std::int64_t, 3> out{};
  for (int a = 0; a < 3; ++a) out[std::size_t(a)] = predict_from(k[a], 1, context, "μ");
  return out;
}

// The codes of `old` changed by `d` (docs/FORMAT.md "Change stream"); the one derivation the
// encoder and a decoder share.
struct ChangeCodes {
  QuantCodes codes;
  Gaussian decoded;
};
ChangeCodes change_codes(const Gaussian& old, const std::array<std::int64_t, 10>& d,
                         const Quantiser& q, const std::string& context) {
  auto code = [&](std::int64_t base, std::int64_t delta, const char* what) {
    const std::int64_t v = base + delta;  // both within ±2⁴⁰ (checked), so no overflow
    if (v > Quantiser::kMaxCode || v < -Quantiser::kMaxCode)
      throw Error(fmt::format("{}: {} code {} is out of range", context, what, v));
    return v;
  };
  for (std::int64_t v : d)
    if (v > 2 * Quantiser::kMaxCode || v < -2 * Quantiser::kMaxCode)
      throw Error(fmt::format("{}: change delta {} is out of range", context, v));
  QuantCodes c;
  c.lambda = code(predict_from(double(old.weight), q.lambda_step(), context, "λ"), d[0], "λ");
  if (c.lambda == 0) throw Error(context + ": a change to λ = 0 (removal is its own decision)");
  const double abs_lambda = double(std::abs(c.lambda)) * q.lambda_step();
  const double ds = q.log_sigma_step(abs_lambda);
  for (int a = 0; a < 3; ++a)
    c.sigma[std::size_t(a)] = code(predict_from(std::log(double(old.sigma[a])), ds, context, "σ"),
                                   d[std::size_t(1 + a)], "σ");
  if (q.rotated())
    for (int a = 0; a < 3; ++a)
      c.rotation[std::size_t(a)] = code(0, d[std::size_t(4 + a)], "rotation");
  Gaussian g = q.dequantise(c);
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(g.sigma[a]) && g.sigma[a] > 0))
      throw Error(fmt::format("{}: σ of the changed function is {}, not finite and > 0", context,
                              g.sigma[a]));
  const auto centre = predict_centre_from(to_double(old.center), abs_lambda, g, q, context);
  for (int a = 0; a < 3; ++a)
    c.centre[std::size_t(a)] = code(centre[std::size_t(a)], d[std::size_t(7 + a)], "μ");
  g = q.dequantise(c);
  for (int a = 0; a < 3; ++a)
    if (!(std::abs(g.center[a]) <= kCentreBound))
      throw Error(fmt::format("{}: μ of the changed function is {}, outside [−{}, {}]", context,
                              g.center[a], kCentreBound, kCentreBound));
  return {c, g};
}

}  // namespace

int lambda_context(std::int64_t lambda_code) {
  const std::uint64_t magnitude =
      lambda_code < 0 ? std::uint64_t(-(lambda_code + 1)) + 1 : std::uint64_t(lambda_code);
  return std::clamp(int(std::bit_width(magnitude)), 3, 3 + kLambdaContexts - 1) - 3;
}

void sort_for_coding(std::vector<Gaussian>& functions) {
  std::vector<std::pair<std::uint64_t, std::size_t>> keys(functions.size());
  for (std::size_t i = 0; i < functions.size(); ++i) keys[i] = {morton_key(functions[i]), i};
  std::stable_sort(keys.begin(), keys.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Gaussian> sorted;
  sorted.reserve(functions.size());
  for (const auto& k : keys) sorted.push_back(functions[k.second]);
  functions = std::move(sorted);
}

namespace {

// g's row after the functions that left `p`, and p as g leaves it (function_symbols' loop body).
SymbolRow row_after(Prediction& p, const Gaussian& g, const Quantiser& q) {
  const QuantCodes c = q.quantise(g);
  if (c.lambda == 0)
    throw std::logic_error("function_symbols: a function with λ = 0 is not stored");
  SymbolRow row{};
  row[0] = c.lambda;
  const double abs_lambda = double(std::abs(c.lambda)) * q.lambda_step();
  const double ds = q.log_sigma_step(abs_lambda);
  row[1] = c.sigma[0] - predict(p.prev_log_sigma1, ds);
  row[2] = c.sigma[1] - c.sigma[0];
  row[3] = c.sigma[2] - c.sigma[1];
  p.prev_log_sigma1 = double(c.sigma[0]) * ds;
  for (int a = 0; a < 3; ++a) row[std::size_t(4 + a)] = c.rotation[std::size_t(a)];
  const Gaussian d = q.dequantise(c);
  const auto centre = predict_centre(p.prev_centre, abs_lambda, d, q);
  for (int a = 0; a < 3; ++a)
    row[std::size_t(7 + a)] = c.centre[std::size_t(a)] - centre[std::size_t(a)];
  p.prev_centre = to_double(d.center);
  return row;
}

Prediction prediction_after(const Gaussian* previous, const Quantiser& q) {
  Prediction p;
  if (previous) (void)row_after(p, *previous, q);
  return p;
}

}  // namespace

std::vector<SymbolRow> function_symbols(std::span<const Gaussian> functions, const Quantiser& q) {
  std::vector<SymbolRow> rows;
  rows.reserve(functions.size());
  Prediction p;
  for (const Gaussian& g : functions) rows.push_back(row_after(p, g, q));
  return rows;
}

SymbolRow function_row(const Gaussian* previous, const Gaussian& g, const Quantiser& q) {
  Prediction p = prediction_after(previous, q);
  return row_after(p, g, q);
}

Gaussian function_of_row(const Gaussian* previous, const SymbolRow& row, const Quantiser& q) {
  const Prediction p = prediction_after(previous, q);
  QuantCodes c;
  c.lambda = row[0];
  if (c.lambda == 0) throw std::logic_error("function_of_row: a row with λ = 0");
  const double abs_lambda = double(std::abs(c.lambda)) * q.lambda_step();
  const double ds = q.log_sigma_step(abs_lambda);
  c.sigma[0] = predict(p.prev_log_sigma1, ds) + row[1];
  c.sigma[1] = c.sigma[0] + row[2];
  c.sigma[2] = c.sigma[1] + row[3];
  if (q.rotated())
    for (int a = 0; a < 3; ++a) c.rotation[std::size_t(a)] = row[std::size_t(4 + a)];
  const Gaussian d = q.dequantise(c);
  const auto centre = predict_centre(p.prev_centre, abs_lambda, d, q);
  for (int a = 0; a < 3; ++a)
    c.centre[std::size_t(a)] = centre[std::size_t(a)] + row[std::size_t(7 + a)];
  return q.dequantise(c);
}

FunctionChange replacement(std::uint32_t index, const Gaussian& old, const Gaussian& now,
                           const Quantiser& q) {
  const QuantCodes target = q.quantise(now);
  if (target.lambda == 0) throw std::logic_error("replacement: the new function has λ = 0");
  // The predictions come from old and the new λ, σ: solve for the deltas column by column.
  FunctionChange ch;
  ch.index = index;
  const std::string context = "replacement";
  std::array<std::int64_t, 10> d{};
  d[0] = target.lambda - predict_from(double(old.weight), q.lambda_step(), context, "λ");
  // With λ known, the σ predictions are fixed; with σ, μ's.
  const double abs_lambda = double(std::abs(target.lambda)) * q.lambda_step();
  const double ds = q.log_sigma_step(abs_lambda);
  for (int a = 0; a < 3; ++a)
    d[std::size_t(1 + a)] = target.sigma[std::size_t(a)] -
                            predict_from(std::log(double(old.sigma[a])), ds, context, "σ");
  if (q.rotated())
    for (int a = 0; a < 3; ++a) d[std::size_t(4 + a)] = target.rotation[std::size_t(a)];
  const Gaussian shape = q.dequantise(target);
  const auto centre = predict_centre_from(to_double(old.center), abs_lambda, shape, q, context);
  for (int a = 0; a < 3; ++a)
    d[std::size_t(7 + a)] = target.centre[std::size_t(a)] - centre[std::size_t(a)];
  ch.delta = d;
  if (change_codes(old, ch.delta, q, context).codes != target)
    throw std::logic_error("replacement: the change does not reproduce the function's codes");
  return ch;
}

Gaussian apply_change(const Gaussian& old, const FunctionChange& change, const Quantiser& q,
                      const std::string& context) {
  return change_codes(old, change.delta, q, context).decoded;
}

std::vector<std::uint8_t> encode_changes(std::span<const FunctionChange> changes,
                                         std::uint32_t base, bool rotated, StreamModels* models) {
  ModelsInUse use(models);
  RangeEncoder enc(use.m->adapt_shift);
  ChangeModels& m = use.m->changes;
  std::size_t k = 0;
  int previous = 0;
  for (std::uint32_t j = 0; j < base; ++j) {
    const bool changed = k < changes.size() && changes[k].index == j;
    enc.bit(m.changed[previous], changed ? 1 : 0);
    previous = changed ? 1 : 0;
    if (!changed) continue;
    const FunctionChange& c = changes[k++];
    enc.bit(m.removed, c.removed ? 1 : 0);
    if (c.removed) continue;
    for (int col = 0; col < kSymbolColumns; ++col) {
      if (!rotated && col >= 4 && col < 7) continue;
      enc.integer(m.delta[col], c.delta[std::size_t(col)]);
    }
  }
  if (k != changes.size())
    throw std::logic_error("encode_changes: changes not in increasing order below the base");
  return enc.finish();
}

std::vector<FunctionChange> decode_changes(std::span<const std::uint8_t> bytes, std::uint32_t base,
                                           bool rotated, const std::string& context,
                                           StreamModels* models) {
  if (base > kMaxDecisionsPerByte * (bytes.size() + 1))
    throw Error(fmt::format("{}: changes to {} functions cannot fit in a {}-byte change stream",
                            context, base, bytes.size()));
  ModelsInUse use(models);
  RangeDecoder dec(bytes, use.m->adapt_shift);
  ChangeModels& m = use.m->changes;
  std::vector<FunctionChange> out;
  int previous = 0;
  for (std::uint32_t j = 0; j < base; ++j) {
    if (dec.overrun() > 4)
      throw Error(fmt::format("{}: change stream ends at function {} of {}", context, j, base));
    const bool changed = dec.bit(m.changed[previous]) != 0;
    previous = changed ? 1 : 0;
    if (!changed) continue;
    FunctionChange c;
    c.index = j;
    c.removed = dec.bit(m.removed) != 0;
    if (!c.removed)
      for (int col = 0; col < kSymbolColumns; ++col) {
        if (!rotated && col >= 4 && col < 7) continue;
        const std::int64_t v = dec.integer(m.delta[col]);
        if (v > 2 * Quantiser::kMaxCode || v < -2 * Quantiser::kMaxCode)
          throw Error(
              fmt::format("{}: function {}: change delta {} is out of range", context, j, v));
        c.delta[std::size_t(col)] = v;
      }
    out.push_back(c);
  }
  if (dec.overrun() > 4)
    throw Error(fmt::format("{}: change stream is shorter than its {} functions", context, base));
  return out;
}

std::vector<std::uint8_t> encode_functions(std::span<const Gaussian> functions, const Quantiser& q,
                                           StreamModels* models) {
  return encode_symbols(function_symbols(functions, q), q.rotated(), models);
}

std::vector<std::uint8_t> encode_symbols(std::span<const SymbolRow> rows, bool rotated,
                                         StreamModels* models) {
  ModelsInUse use(models);
  RangeEncoder enc(use.m->adapt_shift);
  FunctionModels& s = use.m->functions;
  for (const SymbolRow& row : rows) {
    enc.integer(s.lambda, row[0]);
    const int k = use.m->by_lambda ? lambda_context(row[0]) : 0;
    for (int a = 0; a < 3; ++a) enc.integer(s.sigma[k][a], row[std::size_t(1 + a)]);
    if (rotated)
      for (int a = 0; a < 3; ++a) enc.integer(s.rotation[a], row[std::size_t(4 + a)]);
    for (int a = 0; a < 3; ++a) enc.integer(s.centre[k][a], row[std::size_t(7 + a)]);
  }
  return enc.finish();
}

std::vector<Gaussian> decode_functions(std::span<const std::uint8_t> bytes, std::uint64_t count,
                                       const Quantiser& q, const std::string& context,
                                       StreamModels* models) {
  if (count > kMaxFunctionsPerByte * (bytes.size() + 1))
    throw Error(fmt::format("{}: {} functions cannot fit in a {}-byte function stream", context,
                            count, bytes.size()));
  ModelsInUse use(models);
  RangeDecoder dec(bytes, use.m->adapt_shift);
  FunctionModels& s = use.m->functions;
  Prediction p;
  // The stream's length bounds the count, but loosely (a crafted stream of skewed decisions can
  // be dense): the functions must also fit the memory limit, and the vector grows as they decode.
  MemoryBudget{}.require(checked_mul(count, sizeof(Gaussian)),
                         fmt::format("{}: {} functions", context, count));
  std::vector<Gaussian> out;
  out.reserve(std::size_t(std::min<std::uint64_t>(count, 1 << 16)));
  auto checked = [&](std::int64_t v, const char* what, std::uint64_t j) {
    if (v > Quantiser::kMaxCode || v < -Quantiser::kMaxCode)
      throw Error(fmt::format("{}: function {}: {} code {} is out of range", context, j, what, v));
    return v;
  };
  for (std::uint64_t j = 0; j < count; ++j) {
    // The decoder reads zeros past the end; a stream that needs more than it has is short.
    if (dec.overrun() > 4)
      throw Error(
          fmt::format("{}: function stream ends after {} of {} functions", context, j, count));
    QuantCodes c;
    c.lambda = checked(dec.integer(s.lambda), "λ", j);
    if (c.lambda == 0)
      throw Error(fmt::format("{}: function {} has λ = 0 (a vanished function is never stored)",
                              context, j));
    const double abs_lambda = double(std::abs(c.lambda)) * q.lambda_step();
    const double ds = q.log_sigma_step(abs_lambda);
    const int k = use.m->by_lambda ? lambda_context(c.lambda) : 0;
    IntModel* sigma = s.sigma[k];
    IntModel* centre = s.centre[k];
    c.sigma[0] =
        checked(predict(p.prev_log_sigma1, ds) + checked(dec.integer(sigma[0]), "σ", j), "σ", j);
    c.sigma[1] = checked(c.sigma[0] + checked(dec.integer(sigma[1]), "σ", j), "σ", j);
    c.sigma[2] = checked(c.sigma[1] + checked(dec.integer(sigma[2]), "σ", j), "σ", j);
    p.prev_log_sigma1 = double(c.sigma[0]) * ds;
    if (q.rotated())
      for (int a = 0; a < 3; ++a)
        c.rotation[std::size_t(a)] = checked(dec.integer(s.rotation[a]), "rotation", j);
    // μ's steps need the decoded σ (and its codes' axes the rotation). A corrupt code must not
    // reach the next prediction as an infinity or a value whose quotient overflows an integer.
    Gaussian d = q.dequantise(c);
    for (int a = 0; a < 3; ++a)
      if (!(std::isfinite(d.sigma[a]) && d.sigma[a] > 0))
        throw Error(fmt::format("{}: function {}: σ decodes to {}, not finite and > 0", context, j,
                                d.sigma[a]));
    const auto predicted = predict_centre(p.prev_centre, abs_lambda, d, q);
    for (int a = 0; a < 3; ++a)
      c.centre[std::size_t(a)] =
          checked(predicted[std::size_t(a)] + checked(dec.integer(centre[a]), "μ", j), "μ", j);
    d = q.dequantise(c);
    for (int a = 0; a < 3; ++a)
      if (!(std::abs(d.center[a]) <= kCentreBound))
        throw Error(fmt::format("{}: function {}: μ decodes to {}, outside [−{}, {}]", context, j,
                                d.center[a], kCentreBound, kCentreBound));
    p.prev_centre = to_double(d.center);
    out.push_back(d);
  }
  if (dec.overrun() > 4)
    throw Error(
        fmt::format("{}: function stream is shorter than its {} functions", context, count));
  return out;
}

}  // namespace funcvol
