#include "funcvol/codec/temporal_encoder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/unit_step.h"
#include "funcvol/core/error.h"

namespace funcvol {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Quantised frames (format version 3) record their budget and hold their functions in the order
// the function stream codes best; this is the order they are evaluated in, here and by decoders.
void order_for_coding(Frame& frame, const FitOptions& fit) {
  const std::optional<Quantiser> q = fit.quantiser();
  if (!q) return;
  frame.budget = q->budget();
  sort_for_coding(frame.functions);
}

}  // namespace

TemporalEncoder::TemporalEncoder(const Domain& domain, const EncodeOptions& options,
                                 std::size_t first_step)
    : domain_(domain), options_(options), t_(first_step) {
  options_.validate();
  if (options_.settings.temporal != Temporal::IE &&
      first_step % std::size_t(options_.settings.gof) != 0)
    throw std::logic_error("TemporalEncoder: first step " + std::to_string(first_step) +
                           " is not a multiple of GOF " + std::to_string(options_.settings.gof));
}

Frame TemporalEncoder::encode(Samples samples, StepReport* report, FitProfile* profile) {
  const auto t0 = std::chrono::steady_clock::now();
  samples.validate();
  const EncoderSettings& set = options_.settings;
  FitOptions fit = options_.fit_options();
  const bool h1 = fit.norm == Norm::H1;
  const bool any_h1 = h1 || set.pframe_norm == Norm::H1;
  if (any_h1 && samples.gradients.empty()) estimate_gradients(samples, options_.gradients);
  ValueScaling own = value_scaling_of(samples.values, set.normalize);
  if (fit.quant_budget > 0) {
    // Format version 3 stores a frame's offset and scale as float32: evaluate with those.
    own.offset = round_to_float32(own.offset);
    own.scale = round_to_float32(own.scale);
  }
  StepReport local;
  StepReport& rep = report ? *report : local;
  rep.step = t_;
  if (!samples.values.empty()) {
    const auto [lo, hi] = std::minmax_element(samples.values.begin(), samples.values.end());
    rep.value_min = *lo;
    rep.value_max = *hi;
  }

  // Forced mode 3: the first step, every GOF-th step (so each GOF block is independent of the
  // others and can be encoded apart), independent encoding, or a step whose
  // normalisation moved so far that e_th in the group's units is meaningless: above 0.5, or
  // so far below that it nears the support cutoff (a 100× spike in the group's first step
  // shrinks every later step's e_th a hundredfold).
  const double q = own.scale / group_.scale;  // step t's unit in the group's units
  bool forced = t_ == 0 || set.temporal == Temporal::IE || t_ % std::size_t(set.gof) == 0 ||
                !(q * set.e_th < 0.5) || !(q * set.e_th > 4 * set.cutoff);
  Frame frame;
  frame.time = samples.time;
  if (!forced) {
    fit.e_th = q * set.e_th;
    // r(t) = Y(t) − f(t−1) in the group's units (Eq. 3), by adding f(t−1) into a fitter that
    // fits with the P-frame norm if mode 1 follows.
    FitOptions pfit = fit;
    pfit.norm = set.pframe_norm;
    pfit.tuning.joint_neighbours = options_.pframe_joint_neighbours;
    pfit.coarse_levels = 0;  // r(t) is small, separate corrections: no coarse level to fit
    const bool p_h1 = pfit.norm == Norm::H1;
    UnitStep unit = make_unit_step(samples, domain_, group_, h1 || p_h1);
    // (A fitter with the L2 norm ignores the gradients.)
    auto residual = std::make_unique<Fitter>(unit.x, unit.y, unit.gradient, pfit, unit.grid_dims);
    for (const Gaussian& g : previous_) residual->add(g);
    frame.stats.e_max_prev = residual->residual_max() / q;  // Eq. 4, in step t's normalisation
    frame.stats.e_rms_prev = residual->residual_rms() / q;  // Eq. 5
    if (frame.stats.e_max_prev < set.e_th) {
      // Mode 2 (I-frame in the group's units, so f(t−1)'s functions are valid warm starts).
      residual.reset();
      std::vector<Vec3f>().swap(samples.gradients);  // copied into unit
      Fitter fitter(std::move(unit.x), std::move(unit.y), std::move(unit.gradient), fit,
                    unit.grid_dims);
      frame.type = FrameType::I;
      frame.mode = Mode::Reoptimise;
      for (const Gaussian& g : previous_) {
        const Gaussian refined = fitter.refine(g);
        if (refined.support(fit.cutoff).empty()) continue;  // quantised to nothing
        fitter.add(refined);
        frame.functions.push_back(refined);
        if (fitter.converged()) break;  // drop the rest
      }
      // Re-optimising every function may still leave points over e_th: insert as usual.
      rep.fit = fitter.run(frame.functions, profile);
      order_for_coding(frame, fit);
      previous_ = frame.functions;
    } else if (frame.stats.e_rms_prev < set.alpha * set.e_th) {
      // Mode 1 (P-frame): encode only the residual; the frame stores only its new functions.
      frame.type = FrameType::P;
      frame.mode = Mode::Residual;
      unit = UnitStep{};  // the residual fitter holds its own copy (memory of large steps)
      std::vector<Vec3f>().swap(samples.gradients);
      rep.fit = residual->run(frame.functions, profile);
      order_for_coding(frame, pfit);
      previous_.insert(previous_.end(), frame.functions.begin(), frame.functions.end());
    } else {
      forced = true;  // mode 3 below; keep the measured e^prev
    }
  }
  if (forced) {
    frame.type = FrameType::I;
    frame.mode = Mode::Independent;
    fit.e_th = set.e_th;
    UnitStep unit = make_unit_step(samples, domain_, own, h1);
    std::vector<Vec3f>().swap(samples.gradients);  // copied into unit (memory of large steps)
    Fitter fitter(std::move(unit.x), std::move(unit.y), std::move(unit.gradient), fit,
                  unit.grid_dims);
    rep.fit = fitter.run(frame.functions, profile);
    order_for_coding(frame, fit);
    previous_ = frame.functions;
    group_ = own;
  }
  // P-frames are evaluated in their I-frame's units; the frame records the group's (offset,
  // scale) for I-frames (used for evaluation) and the step's own for P-frames (information).
  const ValueScaling stored = frame.type == FrameType::P ? own : group_;
  frame.offset = stored.offset;
  frame.scale = stored.scale;

  // e_max^curr and e_RMS^curr (Eq. 6–7) from an independent decode of f(t) at every point.
  const auto decoded = decode_points(previous_, group_.offset, group_.scale, domain_, set.cutoff,
                                     samples.points->positions);
  const ErrorMeasure m = measure_errors(samples.values, decoded, own.scale);
  frame.stats.e_max_curr = m.e_max;
  frame.stats.e_rms_curr = m.e_rms;
  rep.sum_sq_data = m.sum_sq_data;
  frame.stats.points = samples.size();
  frame.stats.evaluated = std::uint32_t(previous_.size());
  frame.stats.met_threshold = m.e_max < set.e_th;
  frame.stats.seconds = seconds_since(t0);
  ++t_;
  return frame;
}

}  // namespace funcvol
