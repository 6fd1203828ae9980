#include "tf_model.h"

#include <algorithm>

namespace funcvol::viewer {

namespace {

// The model's opacity curve needs two ends to drag; a preset with one point gets a second.
std::vector<OpacityPoint> with_two_points(std::span<const OpacityPoint> points) {
  std::vector<OpacityPoint> p(points.begin(), points.end());
  if (p.size() == 1) {
    const double a = p.front().alpha;
    p = {{0.0, a}, {1.0, a}};
  }
  return p;
}

}  // namespace

TfModel::TfModel(TransferFunction tf)
    : name_(tf.name()),
      colour_(tf.colour_points().begin(), tf.colour_points().end()),
      opacity_(with_two_points(tf.opacity_points())),
      lo_(tf.lo()),
      hi_(tf.hi()),
      function_(std::move(tf)) {
  rebuild();
}

void TfModel::set_preset(std::string_view name) {
  const TransferFunction tf = TransferFunction::preset(name, lo_, hi_);
  name_ = tf.name();
  colour_.assign(tf.colour_points().begin(), tf.colour_points().end());
  opacity_ = with_two_points(tf.opacity_points());
  rebuild();
}

void TfModel::load(const std::filesystem::path& file) {
  const TransferFunction tf = load_paraview_preset(file, lo_, hi_);
  name_ = tf.name();
  colour_.assign(tf.colour_points().begin(), tf.colour_points().end());
  opacity_ = with_two_points(tf.opacity_points());
  rebuild();
}

void TfModel::set_range(double lo, double hi) {
  TransferFunction checked = function_;
  checked.set_range(lo, hi);  // throws for a bad range before anything changes
  lo_ = lo;
  hi_ = hi;
  rebuild();
}

void TfModel::move_point(std::size_t i, double x, double alpha) {
  if (i >= opacity_.size()) return;
  const double left = i > 0 ? opacity_[i - 1].x : 0.0;
  const double right = i + 1 < opacity_.size() ? opacity_[i + 1].x : 1.0;
  opacity_[i] = {std::clamp(x, left, right), std::clamp(alpha, 0.0, 1.0)};
  rebuild();
}

std::size_t TfModel::add_point(double x, double alpha) {
  const OpacityPoint p{std::clamp(x, 0.0, 1.0), std::clamp(alpha, 0.0, 1.0)};
  const auto at = std::upper_bound(opacity_.begin(), opacity_.end(), p.x,
                                   [](double v, const OpacityPoint& q) { return v < q.x; });
  const std::size_t i = std::size_t(at - opacity_.begin());
  opacity_.insert(at, p);
  rebuild();
  return i;
}

void TfModel::remove_point(std::size_t i) {
  if (opacity_.size() <= 2 || i >= opacity_.size()) return;
  opacity_.erase(opacity_.begin() + std::ptrdiff_t(i));
  rebuild();
}

void TfModel::rebuild() {
  function_ = TransferFunction(name_, colour_, opacity_, lo_, hi_, function_.table_size());
  ++revision_;
}

}  // namespace funcvol::viewer
