#include "funcvol/codec/temporal_encoder.h"

#include <fmt/format.h>
#include <xxhash.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "funcvol/codec/code_economy.h"
#include "funcvol/codec/frame_bytes.h"
#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/codec/iframe_smoothing.h"
#include "funcvol/codec/unit_step.h"
#include "funcvol/core/error.h"

namespace funcvol {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Quantised frames (format version 3) record their budget and hold their functions in the order
// the function stream codes best; this is the order they are evaluated in, here and by decoders.
// With `economise`, their codes are then moved to cheaper ones where the residual of `fitter`
// (holding them) allows (codec/code_economy).
void order_for_coding(Frame& frame, const FitOptions& fit, Fitter& fitter, bool economise) {
  const std::optional<Quantiser> q = fit.quantiser();
  if (!q) return;
  frame.budget = q->budget();
  sort_for_coding(frame.functions);
  if (economise) (void)economise_codes(frame.functions, *q, fitter);
}

// The most functions an I-frame's smoothing may add, as a share of the frame's own: on the tornado
// it needs ~1.6 % to bring D(t) at I-frames to the P-frames' mean; data whose I-frames differ
// from the step before at many points would otherwise buy a function per point.
constexpr double kSmoothingShare = 0.02;
// How many more bytes than a fresh I-frame a continuation I-frame may cost where it jumps less.
constexpr double kContinuationAllowance = 0.25;
// How far a P-frame's own budget (β times its e_th in the group's units) may be from its group's
// last for it to quantise with that one instead (format version 7 then stores none: 4 bytes):
// its steps are then at most 10 % finer or coarser than its own.
constexpr double kBudgetCarry = 0.1;

// Mode 2: f(t−1) (`previous`) on this frame's quantisation grid, all of it in `fitter`'s residual;
// then its functions re-optimised one at a time, in order, until e_max^curr < e_th: each refitted
// against the residual without it where a point it reaches is over e_th (Fitter::try_replace),
// dropped where it only hurts; then insertion as usual for what is left. Appends the frame's
// functions to `out`. (Refitting each against Y minus only the ones before it, as a fresh build
// would, let an early small function absorb its neighbours' features: on a still tornado every
// step then doubled the functions.)
FitReport reoptimise(const std::vector<Gaussian>& previous, Fitter& fitter, const FitOptions& fit,
                     std::vector<Gaussian>& out, FitProfile* profile) {
  const std::optional<Quantiser> grid = fit.quantiser();
  std::vector<Gaussian> current;
  for (const Gaussian& g : previous) {
    const Gaussian snapped = grid ? grid->snap(g) : g;
    if (snapped.support(fit.cutoff).empty()) continue;  // quantised to nothing
    fitter.add(snapped);
    current.push_back(snapped);
  }
  std::vector<bool> dropped(current.size(), false);
  for (std::size_t j = 0; j < current.size() && !fitter.converged(); ++j) {
    const Fitter::Replacement r = fitter.try_replace(current[j]);
    if (r.kind == Fitter::Replacement::Kind::Replace) current[j] = r.g;
    dropped[j] = r.kind == Fitter::Replacement::Kind::Remove;
  }
  for (std::size_t j = 0; j < current.size(); ++j)
    if (!dropped[j]) out.push_back(current[j]);
  // Re-optimising every function may still leave points over e_th: insert as usual.
  return fitter.run(out, profile);
}

std::uint64_t hash_of(const PointSet& points) {
  return XXH3_64bits(points.positions.data(), points.positions.size() * sizeof(Vec3));
}

}  // namespace

std::optional<double> TemporalEncoder::smooth(Frame& frame, Fitter& fitter, bool same_points,
                                              double fit_scale, double own_scale) const {
  if (!same_points || p_frame_d_count_ == 0) return std::nullopt;
  // The P-frames' mean D(t), from step t's own units to the fit's.
  const double target = p_frame_d_sum_ / double(p_frame_d_count_) * own_scale / fit_scale;
  if (!(target > 0)) return std::nullopt;
  std::vector<Gaussian> added;
  // A frame's smoothing costs at most kSmoothingShare of its functions.
  const auto cap = std::size_t(std::ceil(kSmoothingShare * double(frame.functions.size())));
  const SmoothingReport report =
      smooth_iframe(fitter, previous_error_, fit_scale, target, cap, added);
  if (!added.empty()) {
    frame.functions.insert(frame.functions.end(), added.begin(), added.end());
    sort_for_coding(frame.functions);
  }
  return report.d_after * fit_scale / own_scale;
}

TemporalEncoder::TemporalEncoder(const Domain& domain, const EncodeOptions& options,
                                 std::size_t first_step)
    : domain_(domain), options_(options), t_(first_step) {
  options_.validate();
  if (options_.settings.temporal != Temporal::IE &&
      first_step % std::size_t(options_.settings.gof) != 0)
    throw std::logic_error("TemporalEncoder: first step " + std::to_string(first_step) +
                           " is not a multiple of GOF " + std::to_string(options_.settings.gof));
}

namespace {

// One way to code step t: the frame, the list L(t) it leaves, the fit that made it and its bytes.
struct Candidate {
  Frame frame;
  std::vector<Gaussian> list;
  FitReport fit;
  std::uint64_t bytes = 0;
  bool met = false;  // the fitter's residual reached e_th (a decoder's check comes after)
  // Better: meets e_th where the other does not, else fewer bytes.
  bool better_than(const Candidate& o) const { return met != o.met ? met : bytes < o.bytes; }
};

}  // namespace

Frame TemporalEncoder::encode(Samples samples, StepReport* report, FitProfile* profile) {
  const auto t0 = std::chrono::steady_clock::now();
  samples.validate();
  const EncoderSettings& set = options_.settings;
  const FrameFormat format = frame_format_for(set);
  const bool rotated = set.basis == Basis::Oriented;
  FitOptions fit = options_.fit_options();
  // The failure guard (EncodeOptions::min_points_per_function): every fit of this step is capped
  // at one function per that many points (at least min_guarded_functions), where that is below
  // the user's cap.
  std::uint32_t guard = 0;
  if (options_.min_points_per_function > 0) {
    const double g =
        std::max(double(options_.min_guarded_functions),
                 std::floor(double(samples.size()) / options_.min_points_per_function));
    if (g < double(samples.size()) && (fit.max_functions == 0 || g < double(fit.max_functions))) {
      guard = std::uint32_t(g);
      fit.max_functions = guard;
    }
  }
  const bool h1 = fit.norm == Norm::H1;
  const bool any_h1 = h1 || set.pframe_norm == Norm::H1;
  // The samples' gradients where an H1 fit needs them and the input has none (again after they
  // were freed, for a second fit of the step).
  auto ensure_gradients = [&] {
    if (!samples.gradients.empty()) return;
    GradientOptions gradients = options_.gradients;
    gradients.axis_scale = domain_.axis_scale;
    estimate_gradients(samples, gradients);
  };
  if (any_h1) ensure_gradients();
  // I-frame smoothing (with --temporal ie there are no P-frames, so no target: nothing to keep).
  // Step t's points against step t − 1's: the same object, or equal positions by their hash (one
  // hash a step, only where the object is another).
  const bool smoothing = options_.smooth_iframes && set.temporal != Temporal::IE;
  std::uint64_t points_hash = previous_points_hash_;
  bool same_points = false;
  if (smoothing) {
    const std::shared_ptr<const PointSet> before = previous_points_.lock();
    if (before != samples.points) points_hash = hash_of(*samples.points);
    same_points = previous_error_.size() == samples.size() &&
                  (before == samples.points || points_hash == previous_points_hash_);
  }
  ValueScaling own = value_scaling_of(samples.values, set.normalize);
  if (fit.quant_budget > 0) {
    // Formats 3 and 4 store a frame's offset and scale as float32: evaluate with those.
    own.offset = round_to_float32(own.offset);
    own.scale = round_to_float32(own.scale);
  }
  // This step's bound, relative to its own scale (e_th, or from the absolute bound).
  const double e_th = set.e_th_for(own.scale);
  if (set.abs_error > 0 && !(e_th > set.cutoff))
    throw OptionError(
        "abs_error",
        fmt::format("{:g} is {:.3g} of the value scale ({:g}) of step {} ({}); bounds down to the "
                    "support cutoff ({:g} of the scale) can be encoded: give a larger bound",
                    set.abs_error, set.abs_error / own.scale, own.scale, t_, samples.source,
                    set.cutoff));
  StepReport local;
  StepReport& rep = report ? *report : local;
  rep.step = t_;
  if (!samples.values.empty()) {
    const auto [lo, hi] = std::minmax_element(samples.values.begin(), samples.values.end());
    rep.value_min = *lo;
    rep.value_max = *hi;
  }
  // A candidate's bytes as the file will hold them (versions 6–7: after the frames before it).
  auto bytes_of = [&](Candidate& c) {
    c.frame.stats.evaluated = std::uint32_t(c.list.size());
    FrameContext context = context_;
    return std::uint64_t(encode_frame(c.frame, std::uint32_t(t_), format, &context).size());
  };

  // Forced mode 3: the first step, every GOF-th step (so each GOF block is independent of the
  // others and can be encoded apart), independent encoding, or a step whose
  // normalisation moved so far that e_th in the group's units is meaningless: above 0.5, or
  // so far below that it nears the support cutoff (a 100× spike in the group's first step
  // shrinks every later step's e_th a hundredfold).
  const double q = own.scale / group_.scale;  // step t's unit in the group's units
  bool forced = t_ == 0 || set.temporal == Temporal::IE || t_ % std::size_t(set.gof) == 0 ||
                !(q * e_th < 0.5) || !(q * e_th > 4 * set.cutoff);
  const bool rate = set.modes == Modes::Rate;
  const bool economise = options_.economise_codes;
  Frame frame;
  frame.time = samples.time;
  std::optional<Candidate> best;  // rate: the best P-frame, against which mode 3 is tried
  if (!forced) {
    fit.e_th = q * e_th;
    // r(t) = Y(t) − f(t−1) in the group's units (Eq. 3), by adding f(t−1) into a fitter that
    // fits with the P-frame norm if mode 1 follows.
    FitOptions pfit = fit;
    pfit.norm = set.pframe_norm;
    pfit.tuning.joint_neighbours = options_.pframe_joint_neighbours;
    pfit.coarse_levels = 0;  // r(t) is small, separate corrections: no coarse level to fit
    // Version 7 leaves a P-frame's budget out where it is the group's last: quantise with that
    // one where this step's own is within kBudgetCarry of it and β stays ≤ 1 (at β = 1 a step
    // whose e_th is below the group's would otherwise be quantised with β > 1). (b / e_th · e_th
    // rounds back to the float32 b exactly: b is a float32.)
    if (format.version >= 7 && context_.budget > 0 && pfit.quant_budget > 0 &&
        std::abs(pfit.quant_budget * pfit.e_th / context_.budget - 1) <= kBudgetCarry &&
        context_.budget / pfit.e_th <= 1)
      pfit.quant_budget = context_.budget / pfit.e_th;
    const bool p_h1 = pfit.norm == Norm::H1;
    UnitStep unit = make_unit_step(samples, domain_, group_, h1 || p_h1);
    // (A fitter with the L2 norm ignores the gradients.)
    auto residual = std::make_unique<Fitter>(unit.x, unit.y, unit.gradient, pfit, unit.grid_dims);
    for (const Gaussian& g : previous_) residual->add(g);
    frame.stats.e_max_prev = residual->residual_max() / q;  // Eq. 4, in step t's normalisation
    frame.stats.e_rms_prev = residual->residual_rms() / q;  // Eq. 5
    if (rate && frame.stats.e_max_prev < e_th) {
      // Skip: f(t − 1) already meets e_th on every point; a frame of no functions is the
      // fewest bytes any frame can take.
      frame.type = FrameType::P;
      frame.mode = Mode::Residual;
    } else if (rate) {
      // Residual (mode 1) and update (mode 4) P-frames, measured in bytes; mode 3 below when
      // the better of them costs more than the group's last independent frame did.
      Candidate a;
      a.frame = frame;
      a.frame.type = FrameType::P;
      a.frame.mode = Mode::Residual;
      a.fit = residual->run(a.frame.functions, profile);
      a.met = residual->converged();
      order_for_coding(a.frame, pfit, *residual, economise);
      residual.reset();
      a.list = next_list(previous_, a.frame, quant_rules_for(format), "residual frame");
      a.bytes = bytes_of(a);
      best = std::move(a);
      if (format.version >= 4 && !previous_.empty()) {
        // (samples keep their gradients: mode 3 may be tried below.)
        Fitter fitter(std::move(unit.x), std::move(unit.y), std::move(unit.gradient), pfit,
                      unit.grid_dims);
        for (const Gaussian& g : previous_) fitter.add(g);
        const Quantiser quantiser = *pfit.quantiser();
        Candidate b;
        b.frame = frame;
        b.frame.type = FrameType::P;
        b.frame.mode = Mode::Update;
        b.frame.base = std::uint32_t(previous_.size());
        auto changes_bytes = [&](std::uint32_t base) {
          StreamModels models = context_.models;  // version 6 codes after the frames before
          return encode_changes(b.frame.changes, base, rotated,
                                format.version >= 6 ? &models : nullptr)
              .size();
        };
        for (std::size_t j = 0; j < previous_.size(); ++j) {
          // Stop refitting once the changes alone cost what the residual frame does.
          if (b.frame.changes.size() % 16 == 15 && changes_bytes(std::uint32_t(j)) >= best->bytes)
            break;
          const Fitter::Replacement r = fitter.try_replace(previous_[j]);
          if (r.kind == Fitter::Replacement::Kind::Replace) {
            b.frame.changes.push_back(replacement(std::uint32_t(j), previous_[j], r.g, quantiser));
          } else if (r.kind == Fitter::Replacement::Kind::Remove) {
            FunctionChange gone;
            gone.index = std::uint32_t(j);
            gone.removed = true;
            b.frame.changes.push_back(gone);
          }
        }
        b.fit = fitter.run(b.frame.functions, profile);
        b.met = fitter.converged();
        order_for_coding(b.frame, pfit, fitter, economise);
        if (b.frame.changes.empty()) {
          b.frame.mode = Mode::Residual;  // nothing changed: a residual frame
          b.frame.base = 0;
        } else {
          b.frame.budget = quantiser.budget();  // also when nothing is added
        }
        b.list = next_list(previous_, b.frame, quant_rules_for(format), "update frame");
        b.bytes = bytes_of(b);
        if (!best->better_than(b)) best = std::move(b);
      }
      if (!(best->met && best->bytes <= last_independent_bytes_)) forced = true;  // try mode 3
    } else if (frame.stats.e_max_prev < e_th) {
      // Mode 2 (I-frame in the group's units, so f(t−1)'s functions are valid warm starts).
      residual.reset();
      std::vector<Vec3f>().swap(samples.gradients);  // copied into unit
      Fitter fitter(std::move(unit.x), std::move(unit.y), std::move(unit.gradient), fit,
                    unit.grid_dims);
      frame.type = FrameType::I;
      frame.mode = Mode::Reoptimise;
      rep.fit = reoptimise(previous_, fitter, fit, frame.functions, profile);
      order_for_coding(frame, fit, fitter, economise);
      (void)smooth(frame, fitter, same_points, group_.scale, own.scale);
      previous_ = frame.functions;
    } else if (frame.stats.e_rms_prev < set.alpha * e_th) {
      // Mode 1 (P-frame): encode only the residual; the frame stores only its new functions.
      frame.type = FrameType::P;
      frame.mode = Mode::Residual;
      unit = UnitStep{};  // the residual fitter holds its own copy (memory of large steps)
      std::vector<Vec3f>().swap(samples.gradients);
      rep.fit = residual->run(frame.functions, profile);
      order_for_coding(frame, pfit, *residual, economise);
      previous_.insert(previous_.end(), frame.functions.begin(), frame.functions.end());
    } else {
      forced = true;  // mode 3 below; keep the measured e^prev
    }
  }
  if (forced) {
    Candidate c;
    c.frame = frame;
    c.frame.type = FrameType::I;
    c.frame.mode = Mode::Independent;
    fit.e_th = e_th;
    UnitStep unit = make_unit_step(samples, domain_, own, h1);
    std::vector<Vec3f>().swap(samples.gradients);  // copied into unit (memory of large steps)
    std::optional<double> c_jump;
    {  // (one fitter of the step at a time: the memory of large steps)
      Fitter fitter(std::move(unit.x), std::move(unit.y), std::move(unit.gradient), fit,
                    unit.grid_dims);
      c.fit = fitter.run(c.frame.functions, profile);
      c.met = fitter.converged();
      order_for_coding(c.frame, fit, fitter, economise);
      c_jump = smooth(c.frame, fitter, same_points, own.scale, own.scale);
    }
    c.list = c.frame.functions;
    c.bytes = bytes_of(c);
    const std::uint64_t fresh_bytes = c.bytes;
    // Rate modes: the continuation (mode 2 from f(t − 1), in the group's units, smoothed too)
    // where the fresh frame was smoothed and the group's units still hold; kept instead of the
    // fresh I-frame when it jumps less and costs at most kContinuationAllowance more bytes.
    const bool try_continuation = rate && c_jump && c.met && !previous_.empty() && q * e_th < 0.5 &&
                                  q * e_th > 4 * set.cutoff;
    bool continued = false;
    // (It re-stores f(t − 1)'s functions, but for those it drops: not tried where they alone
    // are more than the allowance over the fresh frame's.)
    if (try_continuation && double(previous_.size()) <=
                                (1 + kContinuationAllowance) * double(c.frame.functions.size())) {
      Candidate m;
      m.frame = frame;
      m.frame.type = FrameType::I;
      m.frame.mode = Mode::Reoptimise;
      FitOptions mfit = fit;
      mfit.e_th = q * e_th;
      if (h1) ensure_gradients();
      UnitStep munit = make_unit_step(samples, domain_, group_, h1);
      std::vector<Vec3f>().swap(samples.gradients);
      Fitter mfitter(std::move(munit.x), std::move(munit.y), std::move(munit.gradient), mfit,
                     munit.grid_dims);
      m.fit = reoptimise(previous_, mfitter, mfit, m.frame.functions, profile);
      m.met = mfitter.converged();
      order_for_coding(m.frame, mfit, mfitter, economise);
      const std::optional<double> m_jump =
          smooth(m.frame, mfitter, same_points, group_.scale, own.scale);
      m.list = m.frame.functions;
      m.bytes = bytes_of(m);
      if (m.met && m_jump && *m_jump < *c_jump &&
          double(m.bytes) <= (1 + kContinuationAllowance) * double(c.bytes)) {
        c = std::move(m);
        continued = true;
      }
    }
    if (!best || !best->better_than(c)) {
      best = std::move(c);
      if (!continued) group_ = own;  // a continuation stays in the group's units
      last_independent_bytes_ = fresh_bytes;
    }
  }
  if (best) {
    frame = std::move(best->frame);
    previous_ = std::move(best->list);
    rep.fit = best->fit;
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
  rep.e_th = e_th;
  rep.e_max_abs = m.e_max * own.scale;  // (a mode-2 frame's scale is its group's, not its own)
  rep.sum_sq_data = m.sum_sq_data;
  frame.stats.points = samples.size();
  frame.stats.evaluated = std::uint32_t(previous_.size());
  frame.stats.met_threshold = m.e_max < e_th;
  if (guard && !frame.stats.met_threshold && rep.fit.status == FitStatus::FunctionCap)
    throw Error(fmt::format(
        "stopped at {} functions for {} points (more than one per {:g}) with e_max "
        "{:.3g} over the bound ({}): the data varies faster than its samples resolve along some "
        "axis — axes in different units (weigh them with --axis-scale), noise, or a bound too "
        "tight for the data (give a larger --error or --abs); --min-points-per-function 0 lets "
        "the encoder go on",
        guard, samples.size(), options_.min_points_per_function, m.e_max, set.bound_text()));
  if (smoothing) {
    // e(t) for the next I-frame's smoothing, and D(t) = max |e(t) − e(t − 1)| for its target.
    std::vector<float> error(samples.values.size());
    for (std::size_t i = 0; i < error.size(); ++i)
      error[i] = float(double(samples.values[i]) - decoded[i]);
    if (frame.type == FrameType::P && same_points) {
      double d = 0;
      for (std::size_t i = 0; i < error.size(); ++i)
        d = std::max(d, std::abs(double(error[i]) - double(previous_error_[i])));
      p_frame_d_sum_ += d / own.scale;
      ++p_frame_d_count_;
    }
    previous_error_ = std::move(error);
    previous_points_hash_ = points_hash;
    previous_points_ = samples.points;
  }
  frame.stats.seconds = seconds_since(t0);
  if (format.version >= 6) (void)encode_frame(frame, std::uint32_t(t_), format, &context_);
  ++t_;
  return frame;
}

}  // namespace funcvol
