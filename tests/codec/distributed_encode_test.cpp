// The distributed encoder against the oracle encode_series: P "ranks" as threads over an
// in-memory transport must hand on the same frames, bit for bit, in step order, with the same
// summary; errors on a worker reach rank 0 naming the rank.
#include "funcvol/codec/distributed_encode.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

#include "funcvol/codec/frame_message.h"
#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/data/generators.h"

namespace funcvol {
namespace {

// Mailboxes in memory; abort() wakes every blocked receive with an exception (the MPI_Abort of
// the CLI, which ends the job).
class Hub {
 public:
  explicit Hub(int ranks) : boxes_(std::size_t(ranks)) {}
  void post(int to, RankTransport::Message m) {
    std::lock_guard lock(mutex_);
    boxes_[std::size_t(to)].push_back(std::move(m));
    ready_.notify_all();
  }
  RankTransport::Message take(int rank, bool block, bool* got) {
    std::unique_lock lock(mutex_);
    auto& box = boxes_[std::size_t(rank)];
    if (block) ready_.wait(lock, [&] { return aborted_ || !box.empty(); });
    if (aborted_) throw std::runtime_error("job aborted");
    *got = !box.empty();
    if (!*got) return {};
    RankTransport::Message m = std::move(box.front());
    box.pop_front();
    return m;
  }
  void abort() {
    std::lock_guard lock(mutex_);
    aborted_ = true;
    ready_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<std::deque<RankTransport::Message>> boxes_;
  bool aborted_ = false;
};

class ThreadTransport final : public RankTransport {
 public:
  ThreadTransport(Hub& hub, int rank, int size) : hub_(hub), rank_(rank), size_(size) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void send(int to, int tag, std::span<const std::uint8_t> bytes) override {
    hub_.post(to, Message{rank_, tag, {bytes.begin(), bytes.end()}});
  }
  Message receive() override {
    bool got = false;
    return hub_.take(rank_, true, &got);
  }
  std::optional<Message> poll() override {
    bool got = false;
    Message m = hub_.take(rank_, false, &got);
    if (!got) return std::nullopt;
    return m;
  }

 private:
  Hub& hub_;
  int rank_, size_;
};

// A series that fails at one step, as a bad file would.
class FailingSeries final : public Series {
 public:
  FailingSeries(std::unique_ptr<Series> inner, std::size_t bad)
      : inner_(std::move(inner)), bad_(bad) {}
  std::size_t step_count() const override { return inner_->step_count(); }
  Samples read_step(std::size_t i) override {
    if (i == bad_) throw Error("step_" + std::to_string(i) + ".vti: truncated");
    return inner_->read_step(i);
  }
  std::string description() const override { return inner_->description(); }

 private:
  std::unique_ptr<Series> inner_;
  std::size_t bad_;
};

struct Encoded {
  std::vector<std::vector<std::uint8_t>> frames;  // frame + report as bytes, in callback order
  EncodeSummary summary;
  std::size_t max_buffered = 0;
  std::string error;  // rank 0's, if it threw
};

EncodeCallbacks recorder(Encoded& out) {
  EncodeCallbacks c;
  c.frame = [&out](const Frame& f, const StepReport& r) {
    out.frames.push_back(encode_step_message(f, r));
  };
  return c;
}

Encoded run_distributed(int ranks, const EncodeOptions& options, const DistributedOptions& d,
                        std::size_t failing_step = std::size_t(-1)) {
  Hub hub(ranks);
  Encoded out;
  std::vector<std::thread> workers;
  auto series_for = [&] {
    return std::make_unique<FailingSeries>(generated_series(Generator::Gaussians, 9, 11),
                                           failing_step);
  };
  for (int r = 1; r < ranks; ++r)
    workers.emplace_back([&, r] {
      set_default_threads(1);  // OpenMP's setting is per thread: each "rank" one thread, as rank 0
      auto series = series_for();
      ThreadTransport t(hub, r, ranks);
      try {
        encode_series_distributed(*series, options, {}, t, d);
      } catch (const std::exception& e) {  // as the CLI does: rank 0 reports it
        report_worker_error(t, e.what());
      }
    });
  auto series = series_for();
  ThreadTransport t(hub, 0, ranks);
  try {
    const DistributedSummary s = encode_series_distributed(*series, options, recorder(out), t, d);
    out.summary = s.summary;
    out.max_buffered = s.max_buffered_frames;
  } catch (const Error& e) {
    out.error = e.what();
    hub.abort();
  }
  for (auto& w : workers) w.join();
  return out;
}

Encoded run_single(const EncodeOptions& options) {
  Encoded out;
  auto series = generated_series(Generator::Gaussians, 9, 11);
  out.summary = encode_series(*series, options, recorder(out));
  return out;
}

EncodeOptions small_options(Temporal temporal, int gof) {
  EncodeOptions o;
  o.settings.temporal = temporal;
  o.settings.gof = gof;
  o.settings.normalize = Normalize::Max;
  o.smooth_iframes = false;  // a distributed encode never smooths (it needs the step before)
  return o;
}

void expect_same(const Encoded& a, const Encoded& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t t = 0; t < a.frames.size(); ++t) {
    // Every field but the timings, which differ between any two runs.
    StepMessage x = decode_step_message(a.frames[t], "a"),
                y = decode_step_message(b.frames[t], "b");
    x.frame.stats.seconds = y.frame.stats.seconds = 0;
    x.report.fit.seconds = y.report.fit.seconds = 0;
    EXPECT_EQ(encode_step_message(x.frame, x.report), encode_step_message(y.frame, y.report))
        << "step " << t;
  }
  EXPECT_EQ(a.summary.brief(1000).substr(0, a.summary.brief(1000).find(" s=")),
            b.summary.brief(1000).substr(0, b.summary.brief(1000).find(" s=")));
  EXPECT_EQ(a.summary.steps, 11u);
}

class DistributedEncode : public ::testing::Test {
 protected:
  void SetUp() override { set_default_threads(1); }
  void TearDown() override { set_default_threads(0); }
};

TEST_F(DistributedEncode, ThreeRanksMakeTheFramesOfOneProcessInOrder) {
  const EncodeOptions o = small_options(Temporal::DE, 3);  // groups 0-2, 3-5, 6-8, 9-10
  const Encoded one = run_single(o);
  int p_frames = 0;
  for (const auto& f : one.frames)
    p_frames += decode_step_message(f, "x").frame.type == FrameType::P;
  ASSERT_GT(p_frames, 0) << "the series should exercise P-frames across group boundaries";
  const Encoded three = run_distributed(3, o, {});
  ASSERT_EQ(three.error, "");
  expect_same(one, three);
}

// Smoothing asked for but impossible across ranks: said once, and the frames are those of one
// process without it.
TEST_F(DistributedEncode, SmoothingAskedForIsReportedAsNotDone) {
  EncodeOptions o = small_options(Temporal::DE, 3);
  const Encoded one = run_single(o);
  o.smooth_iframes = true;
  Hub hub(1);
  ThreadTransport t(hub, 0, 1);
  Encoded out;
  EncodeCallbacks c = recorder(out);
  std::vector<std::string> warnings;
  c.warning = [&](const std::string& w) { warnings.push_back(w); };
  auto series = generated_series(Generator::Gaussians, 9, 11);
  out.summary = encode_series_distributed(*series, o, c, t, {}).summary;
  EXPECT_EQ(warnings, std::vector<std::string>{kUnsmoothedWarning});
  expect_same(one, out);
  // Not said where there is nothing to smooth (one group; IE, which one process does not smooth
  // either) or nothing was asked.
  struct Case {
    int gof;
    Temporal temporal;
    bool smooth;
  };
  for (const Case& k :
       {Case{16, Temporal::DE, true}, Case{3, Temporal::IE, true}, Case{3, Temporal::DE, false}}) {
    warnings.clear();
    o.settings.gof = k.gof;
    o.settings.temporal = k.temporal;
    o.smooth_iframes = k.smooth;
    EncodeCallbacks only_warnings;
    only_warnings.warning = c.warning;
    auto s = generated_series(Generator::Gaussians, 9, 11);
    Hub h(1);
    ThreadTransport tt(h, 0, 1);
    encode_series_distributed(*s, o, only_warnings, tt, {});
    EXPECT_TRUE(warnings.empty()) << "gof " << k.gof << ", smooth " << k.smooth;
  }
}

// The setup message carries the whole Domain: weighted axes reach the workers too.
TEST_F(DistributedEncode, AxisWeightsReachEveryRank) {
  EncodeOptions o = small_options(Temporal::DE, 3);
  o.axis_scale = Vec3{1, 0.5, 2};
  const Encoded one = run_single(o);
  const Encoded unweighted = run_single(small_options(Temporal::DE, 3));
  const auto w = decode_step_message(one.frames[0], "w").frame.functions;
  const auto u = decode_step_message(unweighted.frames[0], "u").frame.functions;
  EXPECT_FALSE(w.size() == u.size() && w.front().center == u.front().center)
      << "the weights change nothing: the test would not see them lost";
  const Encoded three = run_distributed(3, o, {});
  ASSERT_EQ(three.error, "");
  expect_same(one, three);
}

TEST_F(DistributedEncode, BlocksIndependentStepsAndIdleRanksToo) {
  DistributedOptions blocks;
  blocks.assignment = GroupAssignment::Blocks;
  const EncodeOptions de = small_options(Temporal::DE, 2);
  expect_same(run_single(de), run_distributed(2, de, blocks));
  const EncodeOptions ie = small_options(Temporal::IE, 16);
  expect_same(run_single(ie), run_distributed(4, ie, {}));
  const EncodeOptions one_group =
      small_options(Temporal::DE, 16);  // ranks 1 and 2 have nothing to do
  expect_same(run_single(one_group), run_distributed(3, one_group, {}));
}

// The lookahead bounds what rank 0 buffers: at most lookahead groups of GOF frames.
TEST_F(DistributedEncode, BufferedFramesStayWithinTheLookahead) {
  const EncodeOptions o = small_options(Temporal::IE, 16);  // 11 one-step groups
  DistributedOptions d;
  d.lookahead_groups = 2;
  const Encoded r = run_distributed(3, o, d);
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.frames.size(), 11u);
  EXPECT_LE(r.max_buffered, 2u);
  EXPECT_GE(r.max_buffered, 1u);
}

TEST_F(DistributedEncode, AnErrorOnAWorkerReachesRankZeroNamingTheRank) {
  const EncodeOptions o = small_options(Temporal::DE, 2);  // step 5 is in group 2, rank 2 of 3
  const Encoded r = run_distributed(3, o, {}, 5);
  EXPECT_NE(r.error.find("rank 2: step_5.vti: truncated"), std::string::npos) << r.error;
  EXPECT_LT(r.frames.size(), 11u);
}

TEST_F(DistributedEncode, AnErrorOnRankZeroIsThrownThere) {
  const EncodeOptions o = small_options(Temporal::DE, 2);
  const Encoded r = run_distributed(2, o, {}, 1);  // group 0 is rank 0's
  EXPECT_NE(r.error.find("step_1.vti: truncated"), std::string::npos) << r.error;
  EXPECT_EQ(r.error.find("rank"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace funcvol
