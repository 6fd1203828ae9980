// viewer/tf_model: the transfer function the editor changes — colours from a preset or a
// ParaView file, an opacity curve of control points the user drags, adds and removes, and the
// value range — rebuilt into a TransferFunction after every change. Kept apart from the ImGui
// drawing so that its rules (points stay in order, at least two, α in [0, 1]) are tested.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "funcvol/io/paraview_preset.h"
#include "funcvol/render/transfer_function.h"

namespace funcvol::viewer {

class TfModel {
 public:
  explicit TfModel(TransferFunction tf);

  // A preset's colours and opacity over the current range; throws Error for an unknown name.
  void set_preset(std::string_view name);
  // A ParaView colormap file over the current range; throws Error "FILE: problem".
  void load(const std::filesystem::path& file);
  void save(const std::filesystem::path& file) const { save_paraview_preset(function_, file); }
  void set_range(double lo, double hi);  // throws Error unless lo < hi, both finite

  const std::vector<OpacityPoint>& points() const { return opacity_; }
  // Moves point i to (x, α): x stays between its neighbours, α within [0, 1].
  void move_point(std::size_t i, double x, double alpha);
  // Inserts a point in order and returns its index.
  std::size_t add_point(double x, double alpha);
  // Removes point i unless only two are left (a curve needs both ends).
  void remove_point(std::size_t i);

  const TransferFunction& function() const { return function_; }
  // Changes with every edit, so the viewer knows when to redraw.
  std::uint64_t revision() const { return revision_; }

 private:
  void rebuild();

  std::string name_;
  std::vector<ColourPoint> colour_;
  std::vector<OpacityPoint> opacity_;
  double lo_, hi_;
  TransferFunction function_;
  std::uint64_t revision_ = 0;
};

}  // namespace funcvol::viewer
