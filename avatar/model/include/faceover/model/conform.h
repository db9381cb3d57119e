// faceover/model/conform.h — geometric conformance of the generic head to the 3-D
// feature points with radial basis functions (paper §2.2).
//
// The displacement d(p) = sum_i w_i phi(|p - c_i|) + A p + b is fitted separately
// for x, y and z (three right-hand sides of one kernel system) so that d(c_i) is
// exactly target_i - c_i at every centre c_i: the 39 FDPs plus four dummy points in
// a ring round the neck held at zero displacement, so the neck meets the body.
// Kernel: phi(r) = r^3 by default (the polyharmonic spline of order 3: C2, no creases
// at the FDPs), or phi(r) = r (the 3-D biharmonic spline); both need the affine term,
// with the usual side conditions sum w_i = 0, sum w_i c_i^T = 0. Regularisation:
// none by default (lambda = 0: exact interpolation, which the paper asks for); a
// lambda > 0 is added to the kernel diagonal and trades exactness for smoothness.
// The dense system ((N + 4) x (N + 4)) is solved with Eigen's full-pivoting LU;
// coincident centres are refused.
//
// The skin (head, neck, ears) is deformed vertex by vertex. The eyeballs are
// translated by the displacement of their pupils (3.5/3.6, which are centres), the
// upper teeth by the displacement at their centroid, the lower teeth and tongue by
// the displacement at the lower teeth's centroid, the mouth cavity by the displacement
// at its centroid: rigidly, so they keep their shape.
//
// Threading: plain values, const methods are thread-safe. Errors: faceover::Error.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <glm/glm.hpp>

#include "faceover/model/cancel.h"
#include "faceover/model/head.h"

namespace faceover::model {

enum class RbfKernel : uint32_t {
  Triharmonic = 1,  ///< phi(r) = r^3
  Biharmonic = 2,   ///< phi(r) = r
};

struct RbfOptions {
  RbfKernel kernel = RbfKernel::Triharmonic;
  double regularisation = 0.0;  ///< lambda on the kernel diagonal (m^3 or m); 0 = exact
  CancelCheck cancel;           ///< conform(): polled every few thousand vertices (cancel.h)
};

/// A fitted vector displacement field.
class RbfField {
 public:
  /// Throws faceover::Error if sizes differ, there are fewer than 5 centres, two
  /// centres coincide (closer than 1e-7 m) or the system is singular.
  static RbfField fit(const std::vector<glm::vec3>& centres, const std::vector<glm::vec3>& displacements,
                      const RbfOptions& options = {});
  [[nodiscard]] glm::vec3 displacement(glm::vec3 p) const;
  [[nodiscard]] size_t centre_count() const { return centres_.size(); }

 private:
  std::vector<Eigen::Vector3d> centres_;
  Eigen::MatrixXd weights_;  // N x 3
  Eigen::Matrix<double, 4, 3> affine_;
  RbfKernel kernel_ = RbfKernel::Triharmonic;
};

struct Conformed {
  Head head;
  RbfField field;
};

/// Deforms `generic` so every FDP named in `targets` lands exactly on its target
/// (head space, metres) and the neck ring stays fixed. Targets must name FDPs the
/// head has; at least 5. Normals are recomputed, FDP positions refreshed.
Conformed conform(const Head& generic, const std::map<std::string, glm::vec3>& targets,
                  const RbfOptions& options = {});

}  // namespace faceover::model
