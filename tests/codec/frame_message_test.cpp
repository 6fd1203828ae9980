#include "funcvol/codec/frame_message.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "funcvol/codec/frame_bytes.h"
#include "funcvol/core/error.h"

namespace funcvol {
namespace {

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

TEST(FrameMessage, RoundTripsEveryFieldBitForBit) {
  Frame f;
  f.type = FrameType::P;
  f.mode = Mode::Residual;
  f.time = 0.1 + 0.2;
  f.offset = -0.0;
  f.scale = 3.7e-300;  // denormal-adjacent values must survive
  f.stats = {0.07, 0.031, 0.0499999, 0.012, 1.25, 32768, 412, false};
  f.functions = {{0.5f, {0.1f, 0.2f, 0.3f}, {0.01f, 0.02f, 0.03f}},
                 {-1e-38f, {1.f / 3, -0.f, 2.f}, {1e-7f, 5.f, 0.25f}}};
  StepReport rep;
  rep.step = 12345;
  rep.fit = {FitStatus::FunctionCap, 17, 3, 9, 123456789012ull, 2, 0.051, 0.75};
  rep.sum_sq_data = 1.0 / 7;
  rep.value_min = -2.5;
  rep.value_max = std::numeric_limits<double>::max();
  const StepMessage m = decode_step_message(encode_step_message(f, rep), "test");
  EXPECT_EQ(m.report.step, 12345u);
  EXPECT_EQ(m.frame.type, f.type);
  EXPECT_EQ(m.frame.mode, f.mode);
  EXPECT_TRUE(same_bits(m.frame.time, f.time));
  EXPECT_TRUE(same_bits(m.frame.offset, f.offset));  // −0 stays −0
  EXPECT_TRUE(same_bits(m.frame.scale, f.scale));
  EXPECT_TRUE(same_bits(m.frame.stats.e_max_curr, f.stats.e_max_curr));
  EXPECT_TRUE(same_bits(m.frame.stats.seconds, f.stats.seconds));
  EXPECT_EQ(m.frame.stats.points, 32768u);
  EXPECT_EQ(m.frame.stats.evaluated, 412u);
  EXPECT_FALSE(m.frame.stats.met_threshold);
  ASSERT_EQ(m.frame.functions.size(), 2u);
  EXPECT_EQ(std::memcmp(m.frame.functions.data(), f.functions.data(), 2 * sizeof(Gaussian)), 0);
  EXPECT_EQ(m.report.fit.status, FitStatus::FunctionCap);
  EXPECT_EQ(m.report.fit.joint_points, 123456789012ull);
  EXPECT_EQ(m.report.fit.spikes, 3u);
  EXPECT_TRUE(same_bits(m.report.sum_sq_data, rep.sum_sq_data));
  EXPECT_EQ(m.report.value_max, rep.value_max);
}

// The message carries the frame as the container's FRAM payload of format version 2 (one
// serialisation of a Frame): its tail is that payload, byte for byte, rotation included.
TEST(FrameMessage, CarriesTheContainersFramePayload) {
  Frame f;
  f.functions = {{0.5f, {0.1f, 0.2f, 0.3f}, {0.01f, 0.02f, 0.03f}, {0.6f, 0.8f, 0.f, 0.f}}};
  StepReport rep;
  rep.step = 7;
  const auto message = encode_step_message(f, rep);
  const auto payload = encode_frame(f, 7, FrameFormat{2, true});
  ASSERT_GT(message.size(), payload.size());
  EXPECT_TRUE(std::equal(payload.begin(), payload.end(), message.end() - payload.size()));
  const StepMessage m = decode_step_message(message, "test");
  EXPECT_EQ(m.frame.functions[0].rotation.x, 0.8f);
  // A frame the container would refuse is refused here too, naming the problem.
  Frame bad = f;
  bad.functions[0].sigma.y = 0;
  try {
    decode_step_message(encode_step_message(bad, rep), "from rank 1");
    ADD_FAILURE() << "σ = 0 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("from rank 1: function 0: σ"), std::string::npos)
        << e.what();
  }
}

// An update frame (mode 4, which the version-2 payload cannot hold) keeps its mode, base and
// changes; the deltas span the full range of their integers.
TEST(FrameMessage, UpdateFramesKeepTheirChanges) {
  Frame f;
  f.type = FrameType::P;
  f.mode = Mode::Update;
  f.budget = 0.025f;
  f.base = 9;
  FunctionChange a, b;
  a.index = 2;
  a.delta = {-3, 1, 0, 0, 0, 0, 0, std::int64_t(1) << 41, -(std::int64_t(1) << 41), 5};
  b.index = 8;
  b.removed = true;
  f.changes = {a, b};
  f.functions = {{0.5f, {0.1f, 0.2f, 0.3f}, {0.01f, 0.02f, 0.03f}}};
  StepReport rep;
  rep.step = 4;
  const StepMessage m = decode_step_message(encode_step_message(f, rep), "test");
  EXPECT_EQ(m.frame.mode, Mode::Update);
  EXPECT_EQ(m.frame.base, 9u);
  ASSERT_EQ(m.frame.changes.size(), 2u);
  EXPECT_EQ(m.frame.changes[0].index, 2u);
  EXPECT_EQ(m.frame.changes[0].delta, a.delta);
  EXPECT_FALSE(m.frame.changes[0].removed);
  EXPECT_TRUE(m.frame.changes[1].removed);
  EXPECT_EQ(m.frame.functions.size(), 1u);
  // Changes out of order, or past the base, are refused.
  std::swap(f.changes[0], f.changes[1]);
  EXPECT_THROW(decode_step_message(encode_step_message(f, rep), "x"), Error);
  std::swap(f.changes[0], f.changes[1]);
  f.base = 8;
  EXPECT_THROW(decode_step_message(encode_step_message(f, rep), "x"), Error);
}

TEST(FrameMessage, ShortOrInconsistentMessagesAreErrors) {
  Frame f;
  f.functions.resize(3, Gaussian{1.f, {0, 0, 0}, {1, 1, 1}});
  auto bytes = encode_step_message(f, StepReport{});
  auto cut = bytes;
  cut.resize(cut.size() - 5);
  EXPECT_THROW(decode_step_message(cut, "from rank 1"), Error);
  auto bad = bytes;
  bad[0] ^= 0xff;
  EXPECT_THROW(decode_step_message(bad, "from rank 1"), Error);
}

}  // namespace
}  // namespace funcvol
