// An independent reading of docs/FORMAT.md's range coder, integer code and quantisation table
// (sections "Version 3"), written from the page and not from the library: what the format tests
// decode a frame by hand with.
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <random>

#include "funcvol/core/gaussian.h"
#include "funcvol/core/quantiser.h"

namespace funcvol::page {

using Bytes = std::vector<std::uint8_t>;

struct Cursor {
  const Bytes& b;
  std::size_t at = 0;
  std::uint8_t u8() { return b.at(at++); }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      const std::uint8_t x = u8();
      v |= std::uint64_t(x & 0x7f) << shift;
      if (!(x & 0x80)) return v;
    }
  }
  float f32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(u8()) << (8 * i);
    return std::bit_cast<float>(v);
  }
  double f64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(u8()) << (8 * i);
    return std::bit_cast<double>(v);
  }
};

// "A decoder starts with code = the first four bytes and reads zero bytes past the stream's end."
class PageDecoder {
 public:
  // limit: "k is 1, 2, 3 … up to 4" (version 3–5), or 5 (version 6).
  explicit PageDecoder(const Bytes& s, int limit = 4) : s_(s), limit_(limit) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next();
  }
  // "k is 1, 2, 3 for a model's first three decisions and 4 from then on": the count lives in
  // the model beside p.
  int bit(std::uint16_t& p, int& seen) {
    const std::uint32_t bound = (range_ >> 11) * p;
    const int k = std::min(seen + 1, limit_);
    ++seen;
    int b;
    if (code_ < bound) {
      range_ = bound, p = std::uint16_t(p + ((2048 - p) >> k)), b = 0;
    } else {
      code_ -= bound, range_ -= bound, p = std::uint16_t(p - (p >> k)), b = 1;
    }
    while (range_ < (1u << 24)) range_ <<= 8, code_ = (code_ << 8) | next();
    return b;
  }
  int half() {
    std::uint16_t p = 1024;
    int seen = 0;
    return bit(p, seen);  // adapts only the copy (p = 1024 either way)
  }

 private:
  std::uint8_t next() { return pos_ < s_.size() ? s_[pos_++] : 0; }
  const Bytes& s_;
  std::size_t pos_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu, code_ = 0;
  int limit_;
};

// "v = 0 (one decision); if not, its sign; then the bit length n of |v| in unary (n − 1 ones, then
// a zero unless n = 63, each with its own probability by position); then the bits under the leading
// one, the first with a probability per n, the second with one per n and the first bit, the rest
// at ½."
struct PageModel {
  struct P {
    std::uint16_t p = 1024;
    int seen = 0;
  };
  P zero, sign, length[64], top[64][3];
  static int bit(PageDecoder& d, P& m) { return d.bit(m.p, m.seen); }
  std::int64_t read(PageDecoder& d) {
    if (bit(d, zero)) return 0;
    const bool negative = bit(d, sign);
    int n = 1;
    while (n < 63 && bit(d, length[n])) ++n;
    std::uint64_t mag = 1;
    int first = 0;
    for (int k = 0; k < n - 1; ++k) {
      int x;
      if (k == 0)
        x = first = bit(d, top[n][0]);
      else if (k == 1)
        x = bit(d, top[n][1 + first]);
      else
        x = d.half();
      mag = (mag << 1) | std::uint64_t(x);
    }
    return negative ? -std::int64_t(mag) : std::int64_t(mag);
  }
};

// The quantisation table of the page, for the axis basis, with s = b/7.
struct PageSteps {
  double s;
  explicit PageSteps(float b) : s(double(b) / 7) {}
  double lambda() const { return 2 * s; }
  double sigma(double l) const {
    return std::clamp(3 * 2.718281828459045 * s / l, 1.0 / 65536, 0.25);
  }
  double centre(double l, double sigma_a) const {
    const double c = std::min(1.0, 6 * 1.6487212707001282 * s / (1.7320508075688772 * l));
    return std::max(c * sigma_a, 1.0 / 1048576);
  }
};

// The function stream's models, one per kind of integer (the axis basis: no rotation); version 6
// has four sets of σ's and μ's, "chosen by clamp(n, 3, 6) − 3, n the bit length of |k_λ|".
struct PageFunctionModels {
  PageModel lambda;
  PageModel s1[4], s2[4], s3[4], mx[4], my[4], mz[4];
};

// n functions of an axis-basis stream. Versions 3–5 (group = nullptr): fresh models. Version 6:
// the group's models (final shift 5, σ's and μ's by λ), left as the stream leaves them.
inline std::vector<Gaussian> page_functions(const Bytes& stream, std::uint64_t n, float budget,
                                            PageFunctionModels* group = nullptr) {
  const bool by_lambda = group != nullptr;
  PageDecoder d(stream, by_lambda ? 5 : 4);
  PageFunctionModels fresh;
  PageFunctionModels& m = group ? *group : fresh;
  PageModel& lambda = m.lambda;
  const PageSteps steps(budget);
  std::vector<Gaussian> out;
  double prev_l = 0, prev_mu[3] = {0.5, 0.5, 0.5};
  auto round = [](double v) { return std::int64_t(std::nearbyint(v)); };
  for (std::uint64_t j = 0; j < n; ++j) {
    Gaussian g;
    const std::int64_t kl = lambda.read(d);
    g.weight = float(double(kl) * steps.lambda());
    if (kl == 0) {
      out.push_back(g);
      continue;
    }
    const double l = double(std::abs(kl)) * steps.lambda();
    const double ds = steps.sigma(l);
    int set = 0;
    if (by_lambda) {
      int bits = 0;
      for (std::uint64_t v = std::uint64_t(std::abs(kl)); v; v >>= 1) ++bits;
      set = std::clamp(bits, 3, 6) - 3;
    }
    PageModel* centre[3] = {&m.mx[set], &m.my[set], &m.mz[set]};
    const std::int64_t k1 = round(prev_l / ds) + m.s1[set].read(d);
    const std::int64_t k2 = k1 + m.s2[set].read(d);
    const std::int64_t k3 = k2 + m.s3[set].read(d);
    prev_l = double(k1) * ds;
    const std::int64_t ks[3] = {k1, k2, k3};
    for (int a = 0; a < 3; ++a) g.sigma[a] = float(std::exp(double(ks[a]) * ds));
    for (int a = 0; a < 3; ++a) {
      const double dm = steps.centre(l, g.sigma[a]);
      const std::int64_t k = round(prev_mu[a] / dm) + centre[a]->read(d);
      g.center[a] = float(double(k) * dm);
      prev_mu[a] = g.center[a];
    }
    out.push_back(g);
  }
  return out;
}

// The page's rules 1–4 of "Change stream", for the axis basis.
inline Gaussian page_change(const Gaussian& old, const std::int64_t d[7], float budget) {
  const PageSteps steps(budget);
  auto round = [](double v) { return std::int64_t(std::nearbyint(v)); };
  Gaussian g;
  const std::int64_t kl = round(double(old.weight) / steps.lambda()) + d[0];
  g.weight = float(double(kl) * steps.lambda());
  const double l = double(std::abs(kl)) * steps.lambda();
  const double ds = steps.sigma(l);
  for (int a = 0; a < 3; ++a)
    g.sigma[a] =
        float(std::exp(double(round(std::log(double(old.sigma[a])) / ds) + d[1 + a]) * ds));
  for (int a = 0; a < 3; ++a) {
    const double dm = steps.centre(l, g.sigma[a]);
    g.center[a] = float(double(round(double(old.center[a]) / dm) + d[4 + a]) * dm);
  }
  return g;
}

// Test input, not the page: n random functions on q's grid (λ never rounds to 0).
inline std::vector<Gaussian> random_functions(std::uint32_t seed, std::size_t n,
                                              const Quantiser& q) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Gaussian> out;
  for (std::size_t i = 0; i < n; ++i) {
    Gaussian g;
    const double w = 0.05 + u(rng);  // never rounds to λ = 0
    g.weight = float(u(rng) < 0.5 ? -w : w);
    for (int a = 0; a < 3; ++a) {
      g.center[a] = float(u(rng));
      g.sigma[a] = float(0.01 + 0.2 * u(rng));
    }
    out.push_back(q.snap(g));
  }
  return out;
}

}  // namespace funcvol::page
