#include "funcvol/codec/distributed_encode.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <string>

#include "funcvol/codec/frame_message.h"
#include "funcvol/codec/temporal_encoder.h"
#include "funcvol/core/byte_buffer.h"
#include "funcvol/core/error.h"
#include "funcvol/core/memory.h"

namespace funcvol {

namespace {

// Rank 0 → workers: kSetup (step count, unit domain), then kWritten (groups handed on so far) as
// each group completes. Workers → rank 0: kFrame per step, kDone (peak memory) or kError (text).
enum Tag : int { kSetup = 1, kFrame = 2, kDone = 3, kError = 4, kWritten = 5 };

std::vector<std::uint8_t> u64_message(std::uint64_t v) {
  ByteWriter w;
  w.u64(v);
  return w.take();
}

std::uint64_t u64_of(const RankTransport::Message& m) {
  ByteReader r(m.bytes,
               "message " + std::to_string(m.tag) + " from rank " + std::to_string(m.from));
  return r.u64();
}

// Encodes the steps of one group with a fresh TemporalEncoder (the group starts at a forced
// mode-3 step, so this is what an encoder that ran through the earlier steps would make, I-frame
// smoothing aside: it needs the step before the group, which another rank encodes).
template <class Emit>
void encode_group(Series& series, const StepGroup& group, const Domain& domain,
                  const EncodeOptions& options, std::optional<Samples>& first, Emit&& emit) {
  EncodeOptions alone = options;
  alone.smooth_iframes = false;
  TemporalEncoder encoder(domain, alone, group.begin);
  for (std::size_t t = group.begin; t < group.end; ++t) {
    Samples samples;
    if (t == 0 && first) {
      samples = std::move(*first);
      first.reset();
    } else {
      samples = series.read_step(t);
      samples.validate();
    }
    StepReport report;
    Frame frame = encoder.encode(std::move(samples), &report);
    emit(std::move(frame), std::move(report));
  }
}

void run_worker(Series& series, const EncodeOptions& options, RankTransport& transport,
                const DistributedOptions& distributed, std::size_t lookahead) {
  RankTransport::Message setup = transport.receive();
  if (setup.tag != kSetup || setup.from != 0)
    throw Error("rank " + std::to_string(transport.rank()) + ": expected the setup from rank 0");
  ByteReader r(setup.bytes, "setup message");
  const std::uint64_t steps = r.u64();
  Domain domain;
  domain.origin.x = r.f64();
  domain.origin.y = r.f64();
  domain.origin.z = r.f64();
  domain.scale = r.f64();
  for (int a = 0; a < 3; ++a) domain.axis_scale[a] = r.f64();
  if (series.step_count() != steps)
    throw Error(series.description() + ": " + std::to_string(series.step_count()) +
                " steps here, " + std::to_string(steps) + " on rank 0");
  const GroupPlan plan(steps, options.settings, transport.size(), distributed.assignment);
  std::uint64_t written = 0;
  auto wait_for_written = [&](std::uint64_t needed) {
    while (written < needed) {
      const RankTransport::Message m = transport.receive();
      if (m.tag == kWritten) written = std::max(written, u64_of(m));
    }
  };
  std::optional<Samples> none;
  for (std::size_t g : plan.groups_of(transport.rank())) {
    if (g >= lookahead) wait_for_written(g - lookahead + 1);
    encode_group(series, plan.groups()[g], domain, options, none, [&](Frame f, StepReport rep) {
      transport.send(0, kFrame, encode_step_message(f, rep));
    });
  }
  transport.send(0, kDone, u64_message(peak_resident_bytes()));
  // Drain every acknowledgement rank 0 sends, so no message is left unreceived at the end.
  wait_for_written(plan.groups().size());
}

}  // namespace

void report_worker_error(RankTransport& transport, const std::string& what) {
  transport.send(0, kError,
                 std::span(reinterpret_cast<const std::uint8_t*>(what.data()), what.size()));
}

void DistributedOptions::validate() const {
  if (lookahead_groups < 0 || lookahead_groups > 1000000)
    throw OptionError("lookahead_groups",
                      "must be in 0..10^6, got " + std::to_string(lookahead_groups));
}

DistributedSummary encode_series_distributed(Series& series, const EncodeOptions& options,
                                             const EncodeCallbacks& callbacks,
                                             RankTransport& transport,
                                             const DistributedOptions& distributed) {
  options.validate();
  distributed.validate();
  const int ranks = transport.size();
  const std::size_t lookahead =
      std::size_t(distributed.lookahead_groups > 0 ? distributed.lookahead_groups : 2 * ranks);
  if (transport.rank() != 0) {
    run_worker(series, options, transport, distributed, lookahead);
    return {};
  }

  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t steps = series.step_count();
  if (steps == 0) throw Error(series.description() + ": the series has no steps");
  std::optional<Samples> first = series.read_step(0);
  first->validate();
  const SequenceInfo info = sequence_info(series, *first, options);
  if (callbacks.begin) callbacks.begin(info);
  warn_of_axis_spacing(*first, info, options, callbacks);
  const GroupPlan plan(steps, options.settings, ranks, distributed.assignment);
  // (With --temporal ie there are no P-frames and one process smooths nothing either.)
  if (options.smooth_iframes && options.settings.temporal != Temporal::IE &&
      plan.groups().size() > 1 && callbacks.warning)
    callbacks.warning(kUnsmoothedWarning);
  {
    ByteWriter w;
    w.u64(steps);
    const Domain& d = info.domain;
    for (double v : {d.origin.x, d.origin.y, d.origin.z, d.scale, d.axis_scale.x, d.axis_scale.y,
                     d.axis_scale.z})
      w.f64(v);
    for (int r = 1; r < ranks; ++r) transport.send(r, kSetup, w.bytes());
  }

  DistributedSummary result;
  SummaryTally tally;
  std::map<std::size_t, StepMessage> pending;  // frames waiting for an earlier step
  std::size_t next = 0;                        // next step to hand on
  std::uint64_t written = 0;                   // groups handed on completely
  int done = 0;
  std::uint64_t peak = 0;

  auto handle = [&](const RankTransport::Message& m) {
    const std::string who = "rank " + std::to_string(m.from);
    switch (m.tag) {
      case kFrame: {
        StepMessage s = decode_step_message(m.bytes, "frame message from " + who);
        const std::size_t t = s.report.step;
        if (t >= steps || t < next || pending.count(t) || plan.owner(plan.group_of(t)) != m.from)
          throw Error(who + " sent step " + std::to_string(t) + ", which is not its to send");
        pending.emplace(t, std::move(s));
        break;
      }
      case kDone:
        ++done;
        peak = std::max(peak, u64_of(m));
        break;
      case kError:
        throw Error(who + ": " + std::string(m.bytes.begin(), m.bytes.end()));
      default:
        throw Error(who + " sent an unexpected message (tag " + std::to_string(m.tag) + ")");
    }
    result.max_buffered_frames = std::max(result.max_buffered_frames, pending.size());
  };
  auto flush = [&] {
    for (auto it = pending.find(next); it != pending.end(); it = pending.find(next)) {
      tally.add(it->second.frame, it->second.report);
      if (callbacks.frame) callbacks.frame(it->second.frame, it->second.report);
      pending.erase(it);
      if (++next == plan.groups()[written].end) {
        ++written;
        for (int r = 1; r < ranks; ++r) transport.send(r, kWritten, u64_message(written));
      }
    }
  };

  for (std::size_t g : plan.groups_of(0)) {
    while (g >= written + lookahead) {
      handle(transport.receive());
      flush();
    }
    encode_group(
        series, plan.groups()[g], info.domain, options, first, [&](Frame f, StepReport rep) {
          const std::size_t t = rep.step;
          pending.emplace(t, StepMessage{std::move(f), std::move(rep)});
          result.max_buffered_frames = std::max(result.max_buffered_frames, pending.size());
          while (auto m = transport.poll()) handle(*m);
          flush();
        });
  }
  while (next < steps || done < ranks - 1) {
    handle(transport.receive());
    flush();
  }
  result.summary =
      tally.summary(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                    std::max(peak, peak_resident_bytes()));
  return result;
}

}  // namespace funcvol
