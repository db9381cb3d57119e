// The FAP table (ISO/IEC 14496-2 Annex C, Table C-1), checked row by row against
// Greta FAPType.java / Face.java, a Cal3D Mpeg4FDP.cpp table, Xface FapFile.cpp and
// the CANDIDE-3.1.6 FAP units (see docs/mpeg4.md for the cross-check and corrections).
#include "faceover/mpeg4/fap.h"

#include <string>

#include "faceover/support/error.h"

namespace faceover::mpeg4 {
namespace {

using enum FapUnit;
constexpr Directionality U = Directionality::Unidirectional;
constexpr Directionality B = Directionality::Bidirectional;
constexpr Directionality NA = Directionality::None;
constexpr Direction up = Direction::Up;
constexpr Direction down = Direction::Down;
constexpr Direction left = Direction::Left;
constexpr Direction right = Direction::Right;
constexpr Direction fwd = Direction::Forward;
constexpr FapKind T = FapKind::Translation;
constexpr FapKind Rot = FapKind::Rotation;

constexpr std::optional<FdpId> p(int g, int i) { return FdpId{static_cast<uint8_t>(g), static_cast<uint8_t>(i)}; }
constexpr std::optional<FdpId> none = std::nullopt;

constexpr std::array<FapInfo, kFapCount> kTable = {{
    {1, "viseme", "Set of values determining the mixture of two visemes", None, NA, Direction::None, 1, none, none, FapKind::HighLevel},
    {2, "expression", "A set of values determining the mixture of two facial expressions", None, NA, Direction::None, 1, none, none, FapKind::HighLevel},
    {3, "open_jaw", "Vertical jaw displacement (does not affect mouth opening)", MNS, U, down, 2, p(2, 1), none, T},
    {4, "lower_t_midlip", "Vertical top middle inner lip displacement", MNS, B, down, 2, p(2, 2), none, T},
    {5, "raise_b_midlip", "Vertical bottom middle inner lip displacement", MNS, B, up, 2, p(2, 3), none, T},
    {6, "stretch_l_cornerlip", "Horizontal displacement of left inner lip corner", MW, B, left, 2, p(2, 4), none, T},
    {7, "stretch_r_cornerlip", "Horizontal displacement of right inner lip corner", MW, B, right, 2, p(2, 5), none, T},
    {8, "lower_t_lip_lm", "Vertical displacement of midpoint between left corner and middle of top inner lip", MNS, B, down, 2, p(2, 6), none, T},
    {9, "lower_t_lip_rm", "Vertical displacement of midpoint between right corner and middle of top inner lip", MNS, B, down, 2, p(2, 7), none, T},
    {10, "raise_b_lip_lm", "Vertical displacement of midpoint between left corner and middle of bottom inner lip", MNS, B, up, 2, p(2, 8), none, T},
    {11, "raise_b_lip_rm", "Vertical displacement of midpoint between right corner and middle of bottom inner lip", MNS, B, up, 2, p(2, 9), none, T},
    {12, "raise_l_cornerlip", "Vertical displacement of left inner lip corner", MNS, B, up, 2, p(2, 4), none, T},
    {13, "raise_r_cornerlip", "Vertical displacement of right inner lip corner", MNS, B, up, 2, p(2, 5), none, T},
    {14, "thrust_jaw", "Depth displacement of jaw", MNS, U, fwd, 2, p(2, 1), none, T},
    {15, "shift_jaw", "Side to side displacement of jaw", MW, B, right, 2, p(2, 1), none, T},
    {16, "push_b_lip", "Depth displacement of bottom middle lip", MNS, B, fwd, 2, p(2, 3), none, T},
    {17, "push_t_lip", "Depth displacement of top middle lip", MNS, B, fwd, 2, p(2, 2), none, T},
    {18, "depress_chin", "Upward and compressing movement of the chin (like in sadness)", MNS, B, up, 2, p(2, 10), none, T},
    {19, "close_t_l_eyelid", "Vertical displacement of top left eyelid", IRISD, B, down, 3, p(3, 1), none, T},
    {20, "close_t_r_eyelid", "Vertical displacement of top right eyelid", IRISD, B, down, 3, p(3, 2), none, T},
    {21, "close_b_l_eyelid", "Vertical displacement of bottom left eyelid", IRISD, B, up, 3, p(3, 3), none, T},
    {22, "close_b_r_eyelid", "Vertical displacement of bottom right eyelid", IRISD, B, up, 3, p(3, 4), none, T},
    {23, "yaw_l_eyeball", "Horizontal orientation of left eyeball", AU, B, left, 3, p(3, 5), none, Rot},
    {24, "yaw_r_eyeball", "Horizontal orientation of right eyeball", AU, B, left, 3, p(3, 6), none, Rot},
    {25, "pitch_l_eyeball", "Vertical orientation of left eyeball", AU, B, down, 3, p(3, 5), none, Rot},
    {26, "pitch_r_eyeball", "Vertical orientation of right eyeball", AU, B, down, 3, p(3, 6), none, Rot},
    {27, "thrust_l_eyeball", "Depth displacement of left eyeball", ES, B, fwd, 3, p(3, 5), none, T},
    {28, "thrust_r_eyeball", "Depth displacement of right eyeball", ES, B, fwd, 3, p(3, 6), none, T},
    {29, "dilate_l_pupil", "Dilation of left pupil", IRISD, B, Direction::Growing, 3, p(3, 5), none, FapKind::Scale},
    {30, "dilate_r_pupil", "Dilation of right pupil", IRISD, B, Direction::Growing, 3, p(3, 6), none, FapKind::Scale},
    {31, "raise_l_i_eyebrow", "Vertical displacement of left inner eyebrow", ENS, B, up, 4, p(4, 1), none, T},
    {32, "raise_r_i_eyebrow", "Vertical displacement of right inner eyebrow", ENS, B, up, 4, p(4, 2), none, T},
    {33, "raise_l_m_eyebrow", "Vertical displacement of left middle eyebrow", ENS, B, up, 4, p(4, 3), none, T},
    {34, "raise_r_m_eyebrow", "Vertical displacement of right middle eyebrow", ENS, B, up, 4, p(4, 4), none, T},
    {35, "raise_l_o_eyebrow", "Vertical displacement of left outer eyebrow", ENS, B, up, 4, p(4, 5), none, T},
    {36, "raise_r_o_eyebrow", "Vertical displacement of right outer eyebrow", ENS, B, up, 4, p(4, 6), none, T},
    {37, "squeeze_l_eyebrow", "Horizontal displacement of left eyebrow", ES, B, right, 4, p(4, 1), none, T},
    {38, "squeeze_r_eyebrow", "Horizontal displacement of right eyebrow", ES, B, left, 4, p(4, 2), none, T},
    {39, "puff_l_cheek", "Horizontal displacement of left cheek", ES, B, left, 5, p(5, 1), none, T},
    {40, "puff_r_cheek", "Horizontal displacement of right cheek", ES, B, right, 5, p(5, 2), none, T},
    {41, "lift_l_cheek", "Vertical displacement of left cheek", ENS, U, up, 5, p(5, 3), none, T},
    {42, "lift_r_cheek", "Vertical displacement of right cheek", ENS, U, up, 5, p(5, 4), none, T},
    {43, "shift_tongue_tip", "Horizontal displacement of tongue tip", MW, B, right, 6, p(6, 1), none, T},
    {44, "raise_tongue_tip", "Vertical displacement of tongue tip", MNS, B, up, 6, p(6, 1), none, T},
    {45, "thrust_tongue_tip", "Depth displacement of tongue tip", MW, B, fwd, 6, p(6, 1), none, T},
    {46, "raise_tongue", "Vertical displacement of tongue", MNS, B, up, 6, p(6, 2), none, T},
    {47, "tongue_roll", "Rolling of the tongue into U shape", AU, U, Direction::ConcaveUpward, 6, p(6, 3), p(6, 4), Rot},
    {48, "head_pitch", "Head pitch angle from top of spine", AU, B, down, 7, p(7, 1), none, Rot},
    {49, "head_yaw", "Head yaw angle from top of spine", AU, B, left, 7, p(7, 1), none, Rot},
    {50, "head_roll", "Head roll angle from top of spine", AU, B, right, 7, p(7, 1), none, Rot},
    {51, "lower_t_midlip_o", "Vertical top middle outer lip displacement", MNS, B, down, 8, p(8, 1), none, T},
    {52, "raise_b_midlip_o", "Vertical bottom middle outer lip displacement", MNS, B, up, 8, p(8, 2), none, T},
    {53, "stretch_l_cornerlip_o", "Horizontal displacement of left outer lip corner", MW, B, left, 8, p(8, 3), none, T},
    {54, "stretch_r_cornerlip_o", "Horizontal displacement of right outer lip corner", MW, B, right, 8, p(8, 4), none, T},
    {55, "lower_t_lip_lm_o", "Vertical displacement of midpoint between left corner and middle of top outer lip", MNS, B, down, 8, p(8, 5), none, T},
    {56, "lower_t_lip_rm_o", "Vertical displacement of midpoint between right corner and middle of top outer lip", MNS, B, down, 8, p(8, 6), none, T},
    {57, "raise_b_lip_lm_o", "Vertical displacement of midpoint between left corner and middle of bottom outer lip", MNS, B, up, 8, p(8, 7), none, T},
    {58, "raise_b_lip_rm_o", "Vertical displacement of midpoint between right corner and middle of bottom outer lip", MNS, B, up, 8, p(8, 8), none, T},
    {59, "raise_l_cornerlip_o", "Vertical displacement of left outer lip corner", MNS, B, up, 8, p(8, 3), none, T},
    {60, "raise_r_cornerlip_o", "Vertical displacement of right outer lip corner", MNS, B, up, 8, p(8, 4), none, T},
    {61, "stretch_l_nose", "Horizontal displacement of left side of nose", ENS, B, left, 9, p(9, 1), none, T},
    {62, "stretch_r_nose", "Horizontal displacement of right side of nose", ENS, B, right, 9, p(9, 2), none, T},
    {63, "raise_nose", "Vertical displacement of nose tip", ENS, B, up, 9, p(9, 3), none, T},
    {64, "bend_nose", "Horizontal displacement of nose tip", ENS, B, right, 9, p(9, 3), none, T},
    {65, "raise_l_ear", "Vertical displacement of left ear", ENS, B, up, 10, p(10, 1), none, T},
    {66, "raise_r_ear", "Vertical displacement of right ear", ENS, B, up, 10, p(10, 2), none, T},
    {67, "pull_l_ear", "Horizontal displacement of left ear", ENS, B, left, 10, p(10, 3), none, T},
    {68, "pull_r_ear", "Horizontal displacement of right ear", ENS, B, right, 10, p(10, 4), none, T},
}};

constexpr bool numbered_in_order() {
  for (int i = 0; i < kFapCount; ++i)
    if (kTable[static_cast<size_t>(i)].number != i + 1) return false;
  return true;
}
static_assert(numbered_in_order(), "FAP table out of order");

}  // namespace

std::optional<std::pair<Axis, int>> FapInfo::translation() const {
  if (kind != FapKind::Translation) return std::nullopt;
  switch (positive) {
    case Direction::Up: return std::pair{Axis::Y, +1};
    case Direction::Down: return std::pair{Axis::Y, -1};
    case Direction::Left: return std::pair{Axis::X, +1};
    case Direction::Right: return std::pair{Axis::X, -1};
    case Direction::Forward: return std::pair{Axis::Z, +1};
    default: return std::nullopt;
  }
}

std::span<const FapInfo, kFapCount> fap_table() { return kTable; }

const FapInfo& fap(int number) {
  if (number < 1 || number > kFapCount)
    throw Error("FAP number " + std::to_string(number) + " is outside 1..68");
  return kTable[static_cast<size_t>(number - 1)];
}

std::optional<int> find_fap(std::string_view name) {
  for (const FapInfo& f : kTable)
    if (f.name == name) return f.number;
  return std::nullopt;
}

std::optional<int> fap_for(FdpId point, Axis axis) {
  for (const FapInfo& f : kTable) {
    if (f.fdp != point) continue;
    if (auto t = f.translation(); t && t->first == axis) return f.number;
  }
  return std::nullopt;
}

std::string_view to_string(FapUnit u) {
  switch (u) {
    case FapUnit::ES: return "ES";
    case FapUnit::IRISD: return "IRISD";
    case FapUnit::ENS: return "ENS";
    case FapUnit::MNS: return "MNS";
    case FapUnit::MW: return "MW";
    case FapUnit::AU: return "AU";
    case FapUnit::None: return "na";
  }
  return "?";
}

std::string_view to_string(Direction d) {
  switch (d) {
    case Direction::Up: return "up";
    case Direction::Down: return "down";
    case Direction::Left: return "left";
    case Direction::Right: return "right";
    case Direction::Forward: return "forward";
    case Direction::Growing: return "growing";
    case Direction::ConcaveUpward: return "concave upward";
    case Direction::None: return "na";
  }
  return "?";
}

}  // namespace faceover::mpeg4
