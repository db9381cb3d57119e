// faceover/puppet/pose.h — one tick's face in the avatar's own units: what the deformer
// takes, made from the animation chain's FapFrame or from a .fap file's standard FAPs.
//
// FAP values are in FAPU (faceover::mpeg4); the avatar's own FAPU come from its neutral
// FDPs (avatar_fapu(), metres), so the same stream moves a small and a large head alike
// in proportion. Per the table, a translation FAP displaces its FDP from the neutral
// face along its axis and sign: open_jaw = 512 moves 2.1 down by 512 MNS. Lip FAPs are
// displacements from the neutral face too (not from the opened jaw): that is how the
// chain writes them, and what "open_jaw: does not affect mouth opening" in the table
// says. Rotations (23–26 eyeballs, 48–50 head) are in AU = 1e-5 rad, right-handed
// about +x (pitch, positive down), +y (yaw, positive to the face's left), +z (roll,
// positive to the face's right); docs/mpeg4.md.
//
// Threading: plain values and pure functions. Errors: faceover::Error.
#pragma once

#include <array>
#include <bitset>

#include <glm/glm.hpp>

#include "faceover/anim/fap_file.h"
#include "faceover/anim/fap_frame.h"
#include "faceover/model/head.h"
#include "faceover/mpeg4/fapu.h"

namespace faceover::puppet {

struct FacePose {
  /// Displacement of FDP k (dense index) from the neutral face, head space, metres.
  std::array<glm::vec3, mpeg4::kFdpCount> fdp_displacement_m{};
  glm::vec3 head_rotation_rad{0.0f};   ///< (pitch 48, yaw 49, roll 50)
  glm::vec2 left_eye_rad{0.0f};        ///< (yaw 23, pitch 25)
  glm::vec2 right_eye_rad{0.0f};       ///< (yaw 24, pitch 26)
  /// FDPs the stream does not drive (a .fap moves only the FDPs of its FAPs): they
  /// ride on the jaw (deformer.h) instead of holding their neutral place. Empty (the
  /// chain's extended set, or a pose built by hand) = every FDP is driven.
  std::bitset<mpeg4::kFdpCount> undriven;
};

/// The avatar's FAPU measured on its neutral FDPs (metres).
[[nodiscard]] mpeg4::Fapu avatar_fapu(const model::Head& neutral);

/// From the chain: the extended set (every FDP along x, y, z) for the displacements,
/// FAPs 48–50 for the head and 23–26 (where masked) for the eyes.
[[nodiscard]] FacePose pose_from_frame(const anim::FapFrame& frame, const mpeg4::Fapu& fapu);

/// From standard FAPs only (a .fap file): each masked translation FAP moves its FDP;
/// where only one of an inner/outer lip pair (4–13 / 51–60) is masked it moves both,
/// as Xface's player does (FapFile adjustFAPs), so a stream written for either contour
/// moves the whole lip. FAP 1/2 (visemes, expressions) are ignored.
[[nodiscard]] FacePose pose_from_faps(const anim::FapFileFrame& frame, const mpeg4::Fapu& fapu);

}  // namespace faceover::puppet
