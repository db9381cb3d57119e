// RBF conformance (paper §2.2); the kernel and side conditions are in the header.
#include "faceover/model/conform.h"

#include <Eigen/LU>

#include "faceover/support/error.h"

namespace faceover::model {
namespace {

double kernel(RbfKernel k, double r) { return k == RbfKernel::Biharmonic ? r : r * r * r; }

Eigen::Vector3d to_e(glm::vec3 p) { return {p.x, p.y, p.z}; }

}  // namespace

RbfField RbfField::fit(const std::vector<glm::vec3>& centres, const std::vector<glm::vec3>& displacements,
                       const RbfOptions& options) {
  const size_t n = centres.size();
  if (n != displacements.size())
    throw Error("rbf: " + std::to_string(n) + " centres but " + std::to_string(displacements.size()) + " displacements");
  if (n < 5) throw Error("rbf: at least 5 centres are needed, got " + std::to_string(n));
  if (options.regularisation < 0) throw Error("rbf: regularisation must be >= 0");
  RbfField f;
  f.kernel_ = options.kernel;
  for (const auto& c : centres) f.centres_.push_back(to_e(c));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if ((f.centres_[i] - f.centres_[j]).norm() < 1e-7)
        throw Error("rbf: centres " + std::to_string(i) + " and " + std::to_string(j) + " coincide");
  const Eigen::Index N = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N + 4, N + 4);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(N + 4, 3);
  for (Eigen::Index i = 0; i < N; ++i) {
    for (Eigen::Index j = 0; j < N; ++j)
      A(i, j) = kernel(options.kernel, (f.centres_[static_cast<size_t>(i)] - f.centres_[static_cast<size_t>(j)]).norm());
    A(i, i) += options.regularisation;
    A(i, N) = 1.0;
    A(i, N + 1) = f.centres_[static_cast<size_t>(i)].x();
    A(i, N + 2) = f.centres_[static_cast<size_t>(i)].y();
    A(i, N + 3) = f.centres_[static_cast<size_t>(i)].z();
    for (int c = 0; c < 4; ++c) A(N + c, i) = A(i, N + c);
    rhs.row(i) = to_e(displacements[static_cast<size_t>(i)]).transpose();
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (!lu.isInvertible()) throw Error("rbf: the system is singular (are the centres coplanar?)");
  const Eigen::MatrixXd sol = lu.solve(rhs);
  f.weights_ = sol.topRows(N);
  f.affine_ = sol.bottomRows(4);
  return f;
}

glm::vec3 RbfField::displacement(glm::vec3 p) const {
  const Eigen::Vector3d q = to_e(p);
  Eigen::RowVector3d d = affine_.row(0) + q.x() * affine_.row(1) + q.y() * affine_.row(2) + q.z() * affine_.row(3);
  for (size_t i = 0; i < centres_.size(); ++i)
    d += kernel(kernel_, (q - centres_[i]).norm()) * weights_.row(static_cast<Eigen::Index>(i));
  return {static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z())};
}

Conformed conform(const Head& generic, const std::map<std::string, glm::vec3>& targets, const RbfOptions& options) {
  std::vector<glm::vec3> centres, disp;
  for (const auto& [id, target] : targets) {
    auto it = generic.fdps.find(id);
    if (it == generic.fdps.end()) throw Error("conform: the head has no FDP " + id);
    centres.push_back(it->second.position);
    disp.push_back(target - it->second.position);
  }
  for (const auto& c : generic.neck_ring) {
    centres.push_back(c);
    disp.push_back(glm::vec3(0.0f));
  }
  Conformed out{generic, RbfField::fit(centres, disp, options)};
  Head& h = out.head;
  auto& skin = h.part(Part::Skin).mesh.positions;
  for (size_t i = 0; i < skin.size(); ++i) {
    if (i % 4096 == 0) throw_if_cancelled(options.cancel, "the RBF conformance");
    skin[i] += out.field.displacement(skin[i]);
  }
  auto translate = [&](Part part, glm::vec3 t) {
    for (auto& p : h.part(part).mesh.positions) p += t;
  };
  auto centroid = [&](Part part) {
    glm::dvec3 c(0);
    const auto& P = generic.part(part).mesh.positions;
    for (const auto& p : P) c += glm::dvec3(p);
    return glm::vec3(c / static_cast<double>(P.size()));
  };
  // Eyeballs follow their pupils (exact when 3.5/3.6 are targets), rigidly.
  const glm::vec3 left_eye = out.field.displacement(generic.fdps.at("3.5").position);
  const glm::vec3 right_eye = out.field.displacement(generic.fdps.at("3.6").position);
  translate(Part::LeftEye, left_eye);
  translate(Part::RightEye, right_eye);
  // The sockets stay behind their balls (optional parts: older packages have none).
  if (h.find_part(Part::LeftEyeSocket)) translate(Part::LeftEyeSocket, left_eye);
  if (h.find_part(Part::RightEyeSocket)) translate(Part::RightEyeSocket, right_eye);
  translate(Part::UpperTeeth, out.field.displacement(centroid(Part::UpperTeeth)));
  const glm::vec3 lower = out.field.displacement(centroid(Part::LowerTeeth));
  translate(Part::LowerTeeth, lower);
  translate(Part::Tongue, lower);
  translate(Part::MouthCavity, out.field.displacement(centroid(Part::MouthCavity)));
  for (auto& [id, loc] : h.fdps)
    if (!loc.part) loc.position += out.field.displacement(generic.fdps.at(id).position);
  h.refresh_fdp_positions();
  for (auto& hp : h.parts) compute_normals(hp.mesh);
  return out;
}

}  // namespace faceover::model
