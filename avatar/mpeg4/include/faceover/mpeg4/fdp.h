// faceover/mpeg4/fdp.h — the 84 MPEG-4 facial feature points (FDPs).
//
// ISO/IEC 14496-2 Annex C names each feature point "group.index" (2.1 bottom of the
// chin ... 11.6 back of the skull); groups 2..11 hold 14, 14, 6, 4, 4, 1, 10, 15, 10
// and 6 points, 84 in all. This header is the project's own table of them, with a
// dense index 0..83 (in group, then index order) for arrays of per-FDP data.
//
// Coordinates used everywhere in faceover::mpeg4 and faceover::anim follow the
// standard's face frame: +x is the face's own LEFT (the viewer's right), +y is up,
// +z points out of the face (towards the viewer). "Left"/"right" in names and in
// `Side` always mean the face's own left/right.
//
// Threading: immutable static data and pure functions. Errors: faceover::Error
// naming the text or number at fault.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace faceover::mpeg4 {

/// Number of feature points defined by the standard (groups 2..11).
inline constexpr int kFdpCount = 84;

/// Which side of the face a feature point lies on (face's own side).
enum class Side : uint8_t { Left = 1, Right, Centre };

/// An FDP id such as 3.7: group 2..11, index 1..(group size).
struct FdpId {
  uint8_t group = 0;
  uint8_t index = 0;

  /// Parses "3.7". Throws faceover::Error if the text is not "<group>.<index>" or
  /// names no standard feature point.
  static FdpId parse(std::string_view text);
  /// "3.7".
  [[nodiscard]] std::string to_string() const;
  /// Dense index 0..83 (2.1 is 0, 11.6 is 83). Throws faceover::Error if invalid.
  [[nodiscard]] int dense_index() const;
  /// The id at dense index 0..83. Throws faceover::Error when out of range.
  static FdpId from_dense_index(int dense_index);
  /// True if group/index name a standard feature point.
  [[nodiscard]] bool valid() const;

  friend bool operator==(const FdpId&, const FdpId&) = default;
  friend auto operator<=>(const FdpId&, const FdpId&) = default;
};

/// Points per group, for groups 2..11 (index 0 is group 2).
inline constexpr std::array<int, 10> kFdpGroupSizes = {14, 14, 6, 4, 4, 1, 10, 15, 10, 6};

/// One row of the FDP table.
struct FdpInfo {
  FdpId id;
  std::string_view description;  ///< wording after ISO 14496-2 / Ahlberg 2001 App. B
  Side side;
  FdpId partner;                 ///< mirror-image point; itself for a centre point
  bool wording_unverified;       ///< true where the ISO wording is recalled, not sourced
};

/// All 84 rows, in dense-index order.
[[nodiscard]] std::span<const FdpInfo, kFdpCount> fdp_table();
/// Row for an id ("3.7"). Throws faceover::Error for an unknown id.
[[nodiscard]] const FdpInfo& fdp(std::string_view id);
[[nodiscard]] const FdpInfo& fdp(FdpId id);
/// Row for an id, or nullopt when the text names no FDP (never throws).
[[nodiscard]] std::optional<FdpId> find_fdp(std::string_view id);

/// The mirror-image partner of a point (3.7 ↔ 3.12, 8.9 ↔ 8.10, ...); a centre
/// point is its own partner.
[[nodiscard]] FdpId mirror(FdpId id);

}  // namespace faceover::mpeg4
