// codec/function_coding: a frame's functions as a range-coded stream of quantisation codes
// (format version 3, docs/FORMAT.md "Function stream"). Per function, in this order: λ; ln σ₁ as
// a difference from the previous function's, ln σ₂ − ln σ₁, ln σ₃ − ln σ₂; the rotation vector
// (oriented basis only); μ as differences from the previous function's centre. Every prediction
// is taken at the current function's own step (core/quantiser.h), from values already decoded.
// One adaptive model per column (codec/range_coder.h): fresh in every frame in format versions
// 3–5, so a frame decodes alone; carried from frame to frame within a group in version 6
// (StreamModels), since a P-frame is decoded after the frames before it anyway.
// sort_for_coding puts functions in Morton order of μ, so that neighbours in the stream are
// neighbours in space and the differences are small.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "funcvol/codec/frame.h"
#include "funcvol/codec/range_coder.h"
#include "funcvol/core/gaussian.h"
#include "funcvol/core/quantiser.h"

namespace funcvol {

// The adaptive models of the function stream (one per column; version 6: σ's and μ's by the
// bit length of |k_λ|, lambda_context) and of the change stream.
inline constexpr int kLambdaContexts = 4;
struct FunctionModels {
  IntModel lambda, rotation[3];
  IntModel sigma[kLambdaContexts][3], centre[kLambdaContexts][3];
};
struct ChangeModels {
  std::uint16_t changed[2] = {kProbHalf, kProbHalf};  // by whether the previous function changed
  std::uint16_t removed = kProbHalf;
  IntModel delta[10];
};
// What a version-6 stream starts from: the models as the previous frame of its group left them
// (fresh ones at an I-frame). Every function below takes a StreamModels* — nullptr codes with
// fresh models (versions 3–5) — and leaves the models as its stream left them.
struct StreamModels {
  FunctionModels functions;
  ChangeModels changes;
  int adapt_shift = kAdaptShift;  // the models' final rate (codec/range_coder)
  bool by_lambda = false;         // σ's and μ's models chosen by lambda_context (version 6)
};
// Version 6's model for a function's σ and μ codes: the bit length of |k_λ| clamped to 3…6, less
// 3 (the steps of σ and μ shrink as |λ| grows, so their codes grow with it).
int lambda_context(std::int64_t lambda_code);

// Morton (Z-order) of μ on a 2¹⁰ grid over [−0.5, 1.5]³, ties kept in their order (stable).
void sort_for_coding(std::vector<Gaussian>& functions);

// The integers the stream codes for each function, in stream order: λ, the three ln σ differences,
// the rotation (zeros unless q.rotated()), the three μ differences. kSymbolColumns per function;
// a function whose λ code is 0 has only its first symbol coded (the rest are 0). For
// bench/bench_frame_coding, which codes the same symbols with other coders.
inline constexpr int kSymbolColumns = 10;
using SymbolRow = std::array<std::int64_t, kSymbolColumns>;
std::vector<SymbolRow> function_symbols(std::span<const Gaussian> functions, const Quantiser& q);
// One function's row after `previous` (nullptr: g is the first of its frame), as
// function_symbols gives it, and the function a row decodes to after `previous` (what
// decode_functions makes of it): the stream's prediction, for an encoder that weighs a function's
// codes by their cost (codec/code_economy).
SymbolRow function_row(const Gaussian* previous, const Gaussian& g, const Quantiser& q);
Gaussian function_of_row(const Gaussian* previous, const SymbolRow& row, const Quantiser& q);
// The range-coded stream of `rows` (what encode_functions writes for function_symbols' rows).
std::vector<std::uint8_t> encode_symbols(std::span<const SymbolRow> rows, bool rotated,
                                         StreamModels* models = nullptr);

// Codes `functions` (each already snapped by q: q.snap(g) == g; the caller checks) in order.
std::vector<std::uint8_t> encode_functions(std::span<const Gaussian> functions, const Quantiser& q,
                                           StreamModels* models = nullptr);
// `count` functions from `bytes`; throws Error starting with `context` when the stream is short,
// a code is out of range, or a decoded function is not finite. The caller bounds count by the
// stream's length first (kMaxFunctionsPerByte).
std::vector<Gaussian> decode_functions(std::span<const std::uint8_t> bytes, std::uint64_t count,
                                       const Quantiser& q, const std::string& context,
                                       StreamModels* models = nullptr);
// A function costs at least 7 binary decisions of ≥ 0.02 bits each (11-bit probabilities), so a
// stream of L bytes holds fewer than 64·(L + 1) functions: the bound a reader checks a count by.
inline constexpr std::uint64_t kMaxFunctionsPerByte = 64;

// Mode-4 changes (format version 4, docs/FORMAT.md "Change stream"). The change that turns `old`
// into `now` (on q's grid: q.snap(now) == now, λ ≠ 0) for function `index` of L(t−1).
FunctionChange replacement(std::uint32_t index, const Gaussian& old, const Gaussian& now,
                           const Quantiser& q);
// The function a (not removed) change makes of `old`; throws Error starting with `context` when
// a code leaves its range, λ codes 0, or the function is not finite with σ > 0 and |μ| ≤ 8.
Gaussian apply_change(const Gaussian& old, const FunctionChange& change, const Quantiser& q,
                      const std::string& context);
// The change stream of `changes` (increasing indices < base) to a list of `base` functions.
std::vector<std::uint8_t> encode_changes(std::span<const FunctionChange> changes,
                                         std::uint32_t base, bool rotated,
                                         StreamModels* models = nullptr);
// The changes from `bytes`; throws Error starting with `context` when the stream runs short or a
// delta is out of range. The caller bounds base by the stream's length (kMaxDecisionsPerByte).
std::vector<FunctionChange> decode_changes(std::span<const std::uint8_t> bytes, std::uint32_t base,
                                           bool rotated, const std::string& context,
                                           StreamModels* models = nullptr);
// A decision costs at least −log₂(2017/2048) ≈ 0.022 bits, so L bytes hold fewer than 512·(L + 1)
// of them: the bound on base M a reader checks before decoding.
inline constexpr std::uint64_t kMaxDecisionsPerByte = 512;

}  // namespace funcvol
