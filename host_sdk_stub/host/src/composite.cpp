#include "faceover/host/composite.h"

#include <cmath>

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

std::string layer_rule_violation(const ImageRGBA& layer) {
  const float* p = layer.pixels.data();
  const size_t n = layer.pixels.size();
  for (size_t i = 0; i < n; i += 4) {
    const float a = p[i + 3];
    const bool finite = std::isfinite(p[i]) && std::isfinite(p[i + 1]) && std::isfinite(p[i + 2]) && std::isfinite(a);
    const bool alpha_ok = a >= 0.0f && a <= 1.0f;
    const bool premult_ok = a != 0.0f || (p[i] == 0.0f && p[i + 1] == 0.0f && p[i + 2] == 0.0f);
    if (!finite || !alpha_ok || !premult_ok) {
      const size_t px = i / 4;
      const auto x = static_cast<int>(px % static_cast<size_t>(layer.width_px));
      const auto y = static_cast<int>(px / static_cast<size_t>(layer.width_px));
      return std::string(!finite ? "a non-finite value" : !alpha_ok ? "alpha outside [0, 1]" : "RGB non-zero where alpha is 0") +
             " at pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
    }
  }
  return {};
}

}  // namespace faceover::host
