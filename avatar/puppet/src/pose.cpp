// FAP frames -> FacePose in the avatar's own units; see the header.
#include "faceover/puppet/pose.h"

#include "faceover/support/error.h"

namespace faceover::puppet {
namespace {

constexpr int kInnerLipFirst = 4, kInnerLipLast = 13, kOuterLipOffset = 47;  // 4..13 <-> 51..60

void set_rotations(FacePose& pose, const std::bitset<mpeg4::kFapCount>& mask, auto&& value) {
  auto angle = [&](int n) { return mask.test(static_cast<size_t>(n - 1)) ? static_cast<float>(value(n) * mpeg4::kAngleUnitRad) : 0.0f; };
  pose.head_rotation_rad = {angle(mpeg4::kHeadPitch), angle(mpeg4::kHeadYaw), angle(mpeg4::kHeadRoll)};
  pose.left_eye_rad = {angle(23), angle(25)};
  pose.right_eye_rad = {angle(24), angle(26)};
}

}  // namespace

mpeg4::Fapu avatar_fapu(const model::Head& neutral) {
  mpeg4::FdpPositions positions;
  for (const auto& [id, loc] : neutral.fdps)
    if (const auto fdp = mpeg4::find_fdp(id)) positions.set(*fdp, Eigen::Vector3d(loc.position.x, loc.position.y, loc.position.z));
  return mpeg4::fapu_from_neutral(positions);
}

FacePose pose_from_frame(const anim::FapFrame& frame, const mpeg4::Fapu& fapu) {
  FacePose pose;
  for (int k = 0; k < mpeg4::kFdpCount; ++k) {
    const mpeg4::FdpId id = mpeg4::FdpId::from_dense_index(k);
    for (mpeg4::Axis axis : {mpeg4::Axis::X, mpeg4::Axis::Y, mpeg4::Axis::Z}) {
      const int a = mpeg4::axis_index(axis);
      pose.fdp_displacement_m[static_cast<size_t>(k)][a] =
          static_cast<float>(frame.extended[static_cast<size_t>(k)][static_cast<size_t>(a)] * fapu.unit(mpeg4::extended_unit(id, axis)));
    }
  }
  set_rotations(pose, frame.mask, [&](int n) { return static_cast<double>(frame.fap[static_cast<size_t>(n - 1)]); });
  return pose;
}

FacePose pose_from_faps(const anim::FapFileFrame& frame, const mpeg4::Fapu& fapu) {
  std::bitset<mpeg4::kFapCount> mask = frame.mask;
  std::array<double, mpeg4::kFapCount> value = frame.value;
  for (int inner = kInnerLipFirst; inner <= kInnerLipLast; ++inner) {
    const auto i = static_cast<size_t>(inner - 1), o = static_cast<size_t>(inner + kOuterLipOffset - 1);
    if (mask.test(i) && !mask.test(o)) {
      mask.set(o);
      value[o] = value[i];
    } else if (mask.test(o) && !mask.test(i)) {
      mask.set(i);
      value[i] = value[o];
    }
  }
  FacePose pose;
  pose.undriven.set();
  for (const auto& info : mpeg4::fap_table()) {
    if (!mask.test(static_cast<size_t>(info.number - 1)) || info.kind != mpeg4::FapKind::Translation || !info.fdp) continue;
    pose.undriven.reset(static_cast<size_t>(info.fdp->dense_index()));
    const auto t = info.translation();
    if (!t) continue;
    const double metres = value[static_cast<size_t>(info.number - 1)] * fapu.unit(info.unit) * t->second;
    pose.fdp_displacement_m[static_cast<size_t>(info.fdp->dense_index())][mpeg4::axis_index(t->first)] += static_cast<float>(metres);
  }
  set_rotations(pose, mask, [&](int n) { return value[static_cast<size_t>(n - 1)]; });
  return pose;
}

}  // namespace faceover::puppet
