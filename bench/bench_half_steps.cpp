// Continuous time on the tornado (issue 14): for every step t of an encoded tornado .fvol, the
// field at t + ½ three ways, against the tornado formula evaluated at t + ½ on the same grid:
//   continuous  the file at time t + ½ (codec/continuous_time.h: eval --time),
//   decoded     (f̂(t) + f̂(t + 1)) / 2, linear interpolation of the decoded steps,
//   raw         (y(t) + y(t + 1)) / 2, linear interpolation of the raw data,
// each as max and RMS error over all points and half-steps, normalised by the maximum of the data
// at t + ½ (as the file's e_th is). Also how many half-steps fall before an update, residual,
// skip or I-frame. The file must have been encoded from `funcvol gen tornado --size N` with
// time = step index (--time-scale 1). Asserts nothing.
//
//   bench_half_steps FILE.fvol [--time-scale S]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "funcvol/codec/continuous_time.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/data/generators.h"
#include "funcvol/io/container.h"

using namespace funcvol;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_half_steps FILE.fvol [--time-scale S]\n");
    return 2;
  }
  double time_scale = 1;
  if (argc == 4 && std::string(argv[2]) == "--time-scale") time_scale = std::atof(argv[3]);
  const Sequence seq = read_sequence(argv[1]);
  if (seq.info.grids.empty()) {
    std::fprintf(stderr, "%s: no input grid (not a generated tornado)\n", argv[1]);
    return 1;
  }
  const Grid& grid = seq.info.grids.front();
  const int n = grid.dims[0];
  const PointSet points = PointSet::from_grid(grid);
  struct Error {
    double max = 0, sum_sq = 0;
    void add(double e) {
      max = std::max(max, std::abs(e));
      sum_sq += e * e;
    }
  };
  Error continuous, decoded, raw;
  std::map<std::string, int> kinds;
  std::size_t count = 0;
  std::vector<double> f_now = seq.evaluate(0, points.positions);
  std::vector<float> y_now = tornado_magnitude(n, 0);
  for (std::size_t t = 0; t + 1 < seq.size(); ++t) {
    const double half = double(t) + 0.5;
    const std::vector<double> f_next = seq.evaluate(t + 1, points.positions);
    const std::vector<float> y_next = tornado_magnitude(n, double(t + 1) * time_scale);
    const std::vector<float> truth = tornado_magnitude(n, half * time_scale);
    const std::vector<double> at = evaluate_at_time(
        seq, seq.frames[t].time + 0.5 * (seq.frames[t + 1].time - seq.frames[t].time),
        points.positions);
    const double ymax = *std::max_element(truth.begin(), truth.end());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double y = truth[i];
      continuous.add((at[i] - y) / ymax);
      decoded.add((0.5 * (f_now[i] + f_next[i]) - y) / ymax);
      raw.add((0.5 * (double(y_now[i]) + double(y_next[i])) - y) / ymax);
    }
    count += truth.size();
    ++kinds[frame_kind(seq.frames[t + 1])];
    f_now = f_next;
    y_now = y_next;
  }
  std::printf("half-steps of %s: %zu (next frame:", argv[1], seq.size() - 1);
  for (const auto& [k, c] : kinds) std::printf(" %d %s", c, k.c_str());
  std::printf(")\n");
  std::printf("%-34s %10s %10s\n", "at t + 1/2, / max of the data", "max", "RMS");
  auto row = [&](const char* name, const Error& e) {
    std::printf("%-34s %10.4f %10.4f\n", name, e.max, std::sqrt(e.sum_sq / double(count)));
  };
  row("continuous (eval --time)", continuous);
  row("linear, decoded steps", decoded);
  row("linear, raw data", raw);
  return 0;
}
