#include "faceover/host/composite.h"

#include "faceover/support/error.h"

namespace faceover::host {

void composite_over(const ImageRGBA& layer, const ImageRGBA& plate, ImageRGBA& out) {
  if (layer.width_px != plate.width_px || layer.height_px != plate.height_px) {
    throw Error("composite: layer is " + std::to_string(layer.width_px) + "x" + std::to_string(layer.height_px) +
                " but plate is " + std::to_string(plate.width_px) + "x" + std::to_string(plate.height_px));
  }
  if (out.width_px != layer.width_px || out.height_px != layer.height_px) {
    out = ImageRGBA(layer.width_px, layer.height_px);
  }
  const float* l = layer.pixels.data();
  const float* p = plate.pixels.data();
  float* o = out.pixels.data();
  const size_t n = layer.pixels.size();
  // Premultiplied over: the layer already carries its own coverage in RGB.
  for (size_t i = 0; i < n; i += 4) {
    const float k = 1.0f - l[i + 3];
    o[i] = l[i] + p[i] * k;
    o[i + 1] = l[i + 1] + p[i + 1] * k;
    o[i + 2] = l[i + 2] + p[i + 2] * k;
    o[i + 3] = l[i + 3] + p[i + 3] * k;
  }
}

}  // namespace faceover::host
