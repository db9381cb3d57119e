// faceover/mpeg4/fap.h — the 68 MPEG-4 facial animation parameters (FAPs).
//
// ISO/IEC 14496-2 Annex C, Table C-1, as the project's own table: number, name,
// unit (FAPU), uni/bidirectional, direction of a positive value, group and the
// feature point moved. FAP n is 1..68; arrays of FAP values use index n-1.
//
// A displacement FAP value v moves its FDP by v * unit along `translation()`:
// e.g. FAP 3 open_jaw = 512 moves 2.1 down by 512 * MNS0/1024. Rotations (23–26,
// 47–50) are in AU = 1e-5 rad. FAP 1 (viseme) and 2 (expression) are high-level and
// carry no unit. Axes as in fdp.h: +x the face's left, +y up, +z out of the face.
//
// Corrections against the sources the project checked (docs/mpeg4.md): FAP 19 is in
// IRISD (Xface scales it by MNS, a bug there), FAP 15 is in MW (CANDIDE-3 labels it
// MNS), and 61/62 are spelt stretch_*.
//
// Threading: immutable static data. Errors: faceover::Error naming the number/name.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "faceover/mpeg4/fdp.h"

namespace faceover::mpeg4 {

inline constexpr int kFapCount = 68;

/// Face animation parameter units. ES0..MW0 are measured on the neutral face and
/// divided by 1024; AU is the angle unit 1e-5 rad.
enum class FapUnit : uint8_t { ES = 1, IRISD, ENS, MNS, MW, AU, None };

/// Direction of a positive value, relative to the face.
enum class Direction : uint8_t { Up = 1, Down, Left, Right, Forward, Growing, ConcaveUpward, None };

/// Whether a FAP takes signed values (bidirectional) or only positive ones.
enum class Directionality : uint8_t { Unidirectional = 1, Bidirectional, None };

/// How a FAP acts on the face.
enum class FapKind : uint8_t {
  HighLevel = 1,     ///< 1 viseme, 2 expression
  Translation,       ///< moves its FDP along one axis (the bulk of the table)
  Rotation,          ///< eyeball (23–26) and head (48–50) rotations, tongue roll (47)
  Scale,             ///< pupil dilation (29, 30)
};

enum class Axis : uint8_t { X = 1, Y, Z };
/// 0, 1, 2 for X, Y, Z.
constexpr int axis_index(Axis a) { return static_cast<int>(a) - 1; }

/// One row of the FAP table.
struct FapInfo {
  int number;                    ///< 1..68
  std::string_view name;         ///< e.g. "open_jaw"
  std::string_view description;
  FapUnit unit;
  Directionality directionality;
  Direction positive;            ///< movement of a positive value
  int group;                     ///< FAP group 1..10
  std::optional<FdpId> fdp;      ///< feature point moved (eyeballs: the pupil 3.5/3.6)
  std::optional<FdpId> fdp2;     ///< second point (only FAP 47 tongue_roll: 6.4)
  FapKind kind;

  /// For a Translation FAP: the axis it moves along and the sign (+1/-1) of a positive
  /// value on that axis (Down = -Y, Left = +X, Right = -X, Forward = +Z). nullopt otherwise.
  [[nodiscard]] std::optional<std::pair<Axis, int>> translation() const;
};

/// All 68 rows, FAP 1 first.
[[nodiscard]] std::span<const FapInfo, kFapCount> fap_table();
/// Row for FAP `number` (1..68). Throws faceover::Error otherwise.
[[nodiscard]] const FapInfo& fap(int number);
/// FAP number for a name ("open_jaw" → 3), or nullopt.
[[nodiscard]] std::optional<int> find_fap(std::string_view name);
/// The translation FAP that moves `fdp` along `axis`, if the standard defines one.
[[nodiscard]] std::optional<int> fap_for(FdpId fdp, Axis axis);

/// FAP numbers of the head rotations.
inline constexpr int kHeadPitch = 48;
inline constexpr int kHeadYaw = 49;
inline constexpr int kHeadRoll = 50;

/// The angle unit: 1 AU = 1e-5 rad.
inline constexpr double kAngleUnitRad = 1e-5;

[[nodiscard]] std::string_view to_string(FapUnit u);
[[nodiscard]] std::string_view to_string(Direction d);

}  // namespace faceover::mpeg4
