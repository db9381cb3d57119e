// Edge-collapse simplification over the mesh's own vertices, by meshoptimizer.
#include "faceover/render/simplify.h"

#include <algorithm>

#include <meshoptimizer.h>

#include "faceover/support/error.h"

namespace faceover::render {

SimplifyResult simplify(const Mesh& mesh, float target_fraction, float max_error, const std::string& name) {
  mesh.validate(name);
  if (!(target_fraction > 0.0f && target_fraction <= 1.0f))
    throw Error("simplify '" + name + "': target fraction must be in (0, 1]");
  if (!(max_error >= 0.0f)) throw Error("simplify '" + name + "': max error must be >= 0");
  SimplifyResult out;
  const size_t triangles = mesh.indices.size() / 3;
  const size_t target = std::max<size_t>(1, static_cast<size_t>(static_cast<float>(triangles) * target_fraction)) * 3;
  if (target >= mesh.indices.size()) {
    out.indices = mesh.indices;
    return out;
  }
  // meshoptimizer takes the error bound relative to the mesh's extent.
  const float scale = meshopt_simplifyScale(&mesh.positions[0].x, mesh.positions.size(), sizeof(glm::vec3));
  const float relative = scale > 0.0f ? max_error / scale : 0.0f;
  out.indices.resize(mesh.indices.size());
  float result_error = 0;
  const size_t n = meshopt_simplify(out.indices.data(), mesh.indices.data(), mesh.indices.size(), &mesh.positions[0].x,
                                    mesh.positions.size(), sizeof(glm::vec3), target, relative,
                                    meshopt_SimplifyLockBorder, &result_error);
  out.indices.resize(n);
  out.error = result_error * scale;
  return out;
}

}  // namespace faceover::render
