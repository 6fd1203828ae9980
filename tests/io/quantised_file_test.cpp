// Format versions 3 to 7 end to end: a series encoded with quantisation, written, read back, and
// its e_max measured on every input point by an independent brute-force decode of the file's
// functions (the truncated sum of gaussian.h over the list each step's frames make). Grid and
// scattered inputs, both bases, both mode rules, every kind of frame: the bound holds for what the
// decoder reads, and the file reports what it measured. Versions 6 and 7 (models carried within a
// group; 7: a group in one section): reading the frames in any order gives what reading them in
// order gives.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "funcvol/codec/encoder.h"
#include "funcvol/codec/temporal_encoder.h"
#include "funcvol/data/generators.h"
#include "funcvol/io/container.h"
#include "io/container_fixture.h"

namespace funcvol::test {
namespace {

struct Case {
  const char* name;
  bool scattered;
  Basis basis;
  std::uint32_t format_version = 4;
  Modes modes = Modes::Rate;
  Vec3 axis_scale{1, 1, 1};  // ≠ 1: z stretched by its inverse (the same unit data), version 5
};

// Returns the number of P-frames, so the caller can see the residual frames were covered.
int encode_and_check(const Case& c) {
  SCOPED_TRACE(c.name);
  auto points = std::make_shared<PointSet>();
  if (c.scattered) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0, 1);
    for (int i = 0; i < 3000; ++i) points->positions.push_back({u(rng), u(rng), u(rng)});
  } else {
    *points = PointSet::from_grid(unit_grid(14));
  }
  std::vector<std::vector<float>> fields;
  for (int t = 0; t < 6; ++t) fields.push_back(gaussians_field(*points, t));
  const bool weighted = !(c.axis_scale == Vec3{1, 1, 1});
  if (weighted) {
    for (Vec3& p : points->positions)
      p = Vec3{p.x / c.axis_scale.x, p.y / c.axis_scale.y, p.z / c.axis_scale.z};
    points->grid.reset();
  }
  EncodeOptions options;  // defaults: DE, range normalisation, quantised
  options.settings.basis = c.basis;
  options.settings.format_version = c.format_version;
  options.settings.modes = c.modes;
  options.settings.norm = c.basis == Basis::Oriented ? Norm::L2 : Norm::H1;
  options.settings.gof = 4;
  EXPECT_GT(options.settings.quant_budget, 0);
  Sequence seq;
  seq.info.domain = Domain::fit(points->bounds(), c.axis_scale);
  seq.info.world_bounds = points->bounds();
  seq.info.settings = options.settings;
  TemporalEncoder encoder(seq.info.domain, options);
  std::vector<std::vector<float>> values;
  for (int t = 0; t < 6; ++t) {
    Samples s;
    s.points = points;
    s.values = fields[std::size_t(t)];
    s.time = t;
    values.push_back(s.values);
    seq.frames.push_back(encoder.encode(std::move(s)));
  }
  TempDir dir;
  write_sequence(dir / "q.fvol", seq, false);
  const Bytes bytes = read_bytes(dir / "q.fvol");
  EXPECT_EQ(load_u32(bytes, 8), weighted && c.format_version == 4 ? 5u : c.format_version);
  const Sequence back = read_sequence(dir / "q.fvol");
  EXPECT_TRUE(back.info.domain.axis_scale == c.axis_scale);
  if (c.format_version == 4) {
    // The version says whether there are weights: a weighted file called 4, or an unweighted
    // one called 5, is refused (the header is not checksummed; META is).
    Bytes other = bytes;
    store_le(other, 8, weighted ? 4 : 5, 4);
    write_bytes(dir / "other.fvol", other);
    try {
      (void)read_sequence(dir / "other.fvol");
      ADD_FAILURE() << "version " << load_u32(other, 8) << " read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("version 5 is exactly the files with axis weights"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(back.frames.size(), seq.frames.size());
  if (c.format_version >= 6) {
    // Random access: backwards, then every other frame, from one reader (each P-frame decodes
    // its group from the I-frame; a frame read right after its predecessor does not).
    ContainerReader reader(dir / "q.fvol");
    std::vector<std::size_t> order;
    for (std::size_t t = back.frames.size(); t-- > 0;) order.push_back(t);
    for (std::size_t t = 1; t < back.frames.size(); t += 2) order.push_back(t);
    for (std::size_t t : order) {
      const Frame f = reader.read_frame(t);
      const Frame& in_order = back.frames[t];
      EXPECT_EQ(f.functions.size(), in_order.functions.size()) << "frame " << t;
      if (f.functions.size() != in_order.functions.size()) continue;
      for (std::size_t j = 0; j < f.functions.size(); ++j)
        EXPECT_EQ(std::memcmp(&f.functions[j], &in_order.functions[j], sizeof(Gaussian)), 0)
            << "frame " << t << ", function " << j;
      EXPECT_EQ(f.changes.size(), in_order.changes.size()) << "frame " << t;
      EXPECT_EQ(f.stats.evaluated, in_order.stats.evaluated) << "frame " << t;
      EXPECT_EQ(f.offset, in_order.offset) << "frame " << t;
      EXPECT_EQ(f.stats.evaluated, seq.frames[t].stats.evaluated) << "frame " << t;
    }
  }
  int p_frames = 0;
  for (std::size_t t = 0; t < back.frames.size(); ++t) {
    const Frame& f = back.frames[t];
    p_frames += f.type == FrameType::P;
    // Version 4 stores a budget only where there is something quantised to decode.
    if (c.format_version == 3 || !f.functions.empty() || f.mode == Mode::Update) {
      EXPECT_GT(f.budget, 0) << "step " << t;
    }
    const std::vector<Gaussian> fns = back.functions_for(t);
    const Frame& iframe = back.frames[back.iframe_of(t)];
    const ValueScaling own = value_scaling_of(values[t], options.settings.normalize);
    double worst = 0;
    for (std::size_t i = 0; i < points->size(); ++i) {
      const Vec3 u = back.info.domain.unit_from_world(points->positions[i]);
      const double f_hat =
          iframe.offset + iframe.scale * evaluate_sum(fns, u, options.settings.cutoff);
      worst = std::max(worst, std::abs(f_hat - values[t][i]) / own.scale);
    }
    EXPECT_LT(worst, options.settings.e_th) << "step " << t;
    // The file's e_max is this, to the float32 it is stored in (and the sum's order).
    EXPECT_NEAR(f.stats.e_max_curr, worst, 1e-6 + 1e-6 * worst) << "step " << t;
  }
  return p_frames;
}

TEST(QuantisedFile, BoundHoldsOnEveryPointFromTheFileAlone) {
  int p_frames = 0;
  for (const Case& c :
       {Case{"grid, axis", false, Basis::Axis}, Case{"grid, oriented", false, Basis::Oriented},
        Case{"scattered, axis", true, Basis::Axis},
        Case{"scattered, oriented", true, Basis::Oriented},
        Case{"grid, axis, paper modes", false, Basis::Axis, 4, Modes::Paper},
        Case{"grid, axis, version 3", false, Basis::Axis, 3, Modes::Paper},
        Case{
            "grid, axis, z weighted (version 5)", false, Basis::Axis, 4, Modes::Rate, {1, 1, 0.01}},
        Case{"scattered, oriented, x weighted (version 5)",
             true,
             Basis::Oriented,
             4,
             Modes::Rate,
             {4, 1, 1}},
        Case{"scattered, oriented, version 3", true, Basis::Oriented, 3, Modes::Paper},
        Case{"grid, axis, version 6", false, Basis::Axis, 6},
        Case{"scattered, oriented, version 7", true, Basis::Oriented, 7},
        Case{"scattered, oriented, version 8", true, Basis::Oriented, 8},
        Case{"grid, oriented, x weighted, version 8",
             false,
             Basis::Oriented,
             8,
             Modes::Rate,
             {4, 1, 1}},
        Case{"grid, axis, paper modes, version 6", false, Basis::Axis, 6, Modes::Paper},
        Case{
            "grid, axis, z weighted, version 7", false, Basis::Axis, 7, Modes::Rate, {1, 1, 0.01}}})
    p_frames += encode_and_check(c);
  EXPECT_GT(p_frames, 0) << "no P-frame: the test would not cover the residual frames";
}

}  // namespace
}  // namespace funcvol::test
