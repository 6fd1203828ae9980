// codec/code_economy: rate-distortion quantisation of a frame's new functions (a video encoder's
// RDOQ). The fit leaves every point under e_th, most of them with room to spare; a function's
// codes need not be the nearest to what LM found. In stream order, each function's σ, rotation and
// μ symbols (codec/function_coding: differences from the prediction the function before it gives)
// are moved one at a time towards zero — to 0, to half, one step less — and a move is kept where
// it saves bits, the residual stays under e_th on every point the old and the new function reach,
// and Σ r² over those points grows by at most ν·b² per bit saved (ν = `rate`, b the quantisation
// budget; Fitter::try_swap) — the J = D + ν·R of video coding: the slack a move uses is slack
// the next frames do not have, and a move bought with it costs them functions. So the bound
// still holds on every input point, measured on exactly the functions a decoder reads, and the
// file format does not change. λ is left alone (every other step follows from it). Bits are
// estimated from the integer code's length (2·n + 1 for a value of bit length n, 1 for a zero),
// the next function's row included, since its prediction comes from this one. Only a fit that met
// e_th is touched. Sequential and deterministic; each try costs the points the two functions reach.
#pragma once
#include <cstdint>
#include <span>
#include <string>

#include "funcvol/core/gaussian.h"
#include "funcvol/core/quantiser.h"
#include "funcvol/fit/fitter.h"

namespace funcvol {

struct CodeEconomyReport {
  std::uint32_t functions = 0;                   // functions looked at
  std::uint32_t changed = 0;                     // functions whose codes moved
  std::uint32_t tries = 0;                       // swaps tried (each a pass over two supports)
  std::int64_t bits_before = 0, bits_after = 0;  // estimated, over all the frame's rows
  std::int64_t bits_saved = 0;  // the estimates the moves were allowed by (rows i and i + 1 each)
  std::string summary() const;  // one line
};

// The estimated bits of one integer of the function stream (see the header comment).
int estimated_bits(std::int64_t v);

// functions: the frame's new functions in stream order, each on q's grid and already added to
// `fitter` (whose residual is that of the whole frame). Moves codes as described above, keeping
// the order; the fitter's residual follows every move. Does nothing unless fitter.converged().
// rate: ν above (chosen on the tornado, bench/README 2026-12-24); 0 allows no growth of Σ r².
inline constexpr double kEconomyRate = 0.5;
CodeEconomyReport economise_codes(std::span<Gaussian> functions, const Quantiser& q, Fitter& fitter,
                                  double rate = kEconomyRate);

}  // namespace funcvol
