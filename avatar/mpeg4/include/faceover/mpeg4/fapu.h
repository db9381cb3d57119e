// faceover/mpeg4/fapu.h — face animation parameter units from a neutral face.
//
// The five distance units are measured on the face in its neutral pose (ISO/IEC
// 14496-2 §C / Table C-2) and divided by 1024, so a FAP value of 1024 is one whole
// eye separation, mouth width, ...:
//   ES0    = 3.5.x − 3.6.x   pupil to pupil (eye separation)
//   IRISD0 = 3.1.y − 3.3.y   upper to lower inner eyelid, left eye (= iris diameter
//                            in the neutral face); the right eye 3.2/3.4 if the left
//                            is missing
//   ENS0   = 3.5.y − 9.15.y  pupil height to the bottom middle of the nose
//   MNS0   = 9.15.y − 2.2.y  bottom of the nose to the inner upper lip
//   MW0    = 8.3.x − 8.4.x   outer lip corners (see below)
// and AU = 1e-5 rad for angles. Distances are taken as absolute values, so a model
// whose x axis is mirrored still gets positive units; for ES0 and MW0 the full 3-D
// distance is not used (the standard measures along the axis).
//
// MW0: the standard's figure spans the mouth corners; on a neutral face the lips are
// closed and the inner corners 2.4/2.5 coincide with the outer 8.3/8.4. Models differ
// (CANDIDE-3 places the inner corners 20 % further in), so faceover measures the outer
// corners, as CANDIDE-3 and the Cal3D Mpeg4FDP tables do, and falls back to 2.4/2.5
// when 8.3/8.4 are absent. docs/mpeg4.md records the choice.
//
// Units of the result are whatever the positions are in (model units, millimetres,
// camera pixels). Threading: value types. Errors: faceover::Error naming the FDP
// that is missing or the unit that comes out non-positive.
#pragma once

#include <array>
#include <bitset>
#include <optional>

#include <Eigen/Core>

#include "faceover/mpeg4/fap.h"
#include "faceover/mpeg4/fdp.h"

namespace faceover::mpeg4 {

/// The five distance units, already divided by 1024, in the positions' units.
struct Fapu {
  double es = 0;     ///< ES0 / 1024
  double irisd = 0;  ///< IRISD0 / 1024
  double ens = 0;    ///< ENS0 / 1024
  double mns = 0;    ///< MNS0 / 1024
  double mw = 0;     ///< MW0 / 1024

  /// One unit of `u` (AU gives 1e-5, in radians). Throws faceover::Error for None.
  [[nodiscard]] double unit(FapUnit u) const;
  /// {ES, IRISD, ENS, MNS, MW}, the order of VspFaceFrame.fapu.
  [[nodiscard]] std::array<float, 5> as_array() const;
  /// True when every unit is positive.
  [[nodiscard]] bool valid() const;
};

/// Positions of (some of) the 84 FDPs, indexed by FdpId::dense_index().
class FdpPositions {
 public:
  void set(FdpId id, const Eigen::Vector3d& position);
  [[nodiscard]] bool has(FdpId id) const;
  /// Throws faceover::Error naming the FDP when it is not set.
  [[nodiscard]] const Eigen::Vector3d& at(FdpId id) const;
  [[nodiscard]] std::optional<Eigen::Vector3d> find(FdpId id) const;
  [[nodiscard]] int count() const { return static_cast<int>(present_.count()); }

 private:
  std::array<Eigen::Vector3d, kFdpCount> position_{};
  std::bitset<kFdpCount> present_;
};

/// Measures the FAPU on a neutral face. Needs 3.5, 3.6, 9.15, 2.2, (3.1 and 3.3) or
/// (3.2 and 3.4), and (8.3 and 8.4) or (2.4 and 2.5). Throws faceover::Error naming
/// the first missing FDP, or the unit that is zero.
[[nodiscard]] Fapu fapu_from_neutral(const FdpPositions& neutral);

/// The unit used for the extended FAP set (every FDP along every axis, paper §3.2.4):
/// the unit of the standard FAP that moves `fdp` along `axis` where one exists; else
/// the unit of any standard translation FAP on that FDP; else by region (lips, chin,
/// jaw, tongue, teeth: MNS; eyelids and eyeballs: IRISD; everything else: ENS).
[[nodiscard]] FapUnit extended_unit(FdpId fdp, Axis axis);

}  // namespace faceover::mpeg4
