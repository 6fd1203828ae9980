// render/scene: everything a volume renderer needs to know besides the field itself — where the
// eye is, how values become colour and opacity, and what lies behind the volume. Shared by the
// CPU renderer and the GL renderer, so that both draw the same picture of the same Scene.
#pragma once
#include "funcvol/render/camera.h"
#include "funcvol/render/transfer_function.h"

namespace funcvol {

struct Scene {
  Camera camera;
  TransferFunction transfer_function;  // default: grayscale over [0, 1]
  // A dark blue-grey: bright colours of the transfer function stand out, and the box's empty
  // corners do not read as data the way black-on-black shadows would.
  Rgb background{0.09f, 0.10f, 0.12f};
  void validate() const { camera.validate(); }
};

}  // namespace funcvol
