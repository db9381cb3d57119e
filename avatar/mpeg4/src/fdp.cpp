// The FDP table. Wording follows Ahlberg, "CANDIDE-3 — an updated parameterised
// face" (LiTH-ISY-R-2326, 2001) Appendix B, which quotes ISO/IEC 14496-2 Annex C,
// with the left/right corrections recorded in docs/mpeg4.md: 2.6–2.9 and 8.5–8.8
// follow the FAP semantics (2.6 is on the face's left), and 10.7/10.8 follow the
// odd = left rule of every other pair. Rows marked unverified (tongue, teeth, ears
// 10.1–10.6) are recalled wording; their side is certain, their exact phrase is not.
#include "faceover/mpeg4/fdp.h"

#include <charconv>

#include "faceover/support/error.h"

namespace faceover::mpeg4 {
namespace {

constexpr Side L = Side::Left;
constexpr Side R = Side::Right;
constexpr Side C = Side::Centre;

constexpr FdpId id(int g, int i) { return FdpId{static_cast<uint8_t>(g), static_cast<uint8_t>(i)}; }

constexpr std::array<FdpInfo, kFdpCount> kTable = {{
    {id(2, 1), "Bottom of the chin", C, id(2, 1), false},
    {id(2, 2), "Middle point of inner upper lip contour", C, id(2, 2), false},
    {id(2, 3), "Middle point of inner lower lip contour", C, id(2, 3), false},
    {id(2, 4), "Left corner of inner lip contour", L, id(2, 5), false},
    {id(2, 5), "Right corner of inner lip contour", R, id(2, 4), false},
    {id(2, 6), "Midpoint between 2.2 and 2.4 in the inner upper lip contour (left)", L, id(2, 7), false},
    {id(2, 7), "Midpoint between 2.2 and 2.5 in the inner upper lip contour (right)", R, id(2, 6), false},
    {id(2, 8), "Midpoint between 2.3 and 2.4 in the inner lower lip contour (left)", L, id(2, 9), false},
    {id(2, 9), "Midpoint between 2.3 and 2.5 in the inner lower lip contour (right)", R, id(2, 8), false},
    {id(2, 10), "Chin boss", C, id(2, 10), false},
    {id(2, 11), "Chin left corner", L, id(2, 12), false},
    {id(2, 12), "Chin right corner", R, id(2, 11), false},
    {id(2, 13), "Left corner of jaw bone", L, id(2, 14), false},
    {id(2, 14), "Right corner of jaw bone", R, id(2, 13), false},

    {id(3, 1), "Center of upper inner left eyelid", L, id(3, 2), false},
    {id(3, 2), "Center of upper inner right eyelid", R, id(3, 1), false},
    {id(3, 3), "Center of lower inner left eyelid", L, id(3, 4), false},
    {id(3, 4), "Center of lower inner right eyelid", R, id(3, 3), false},
    {id(3, 5), "Center of the pupil of left eye", L, id(3, 6), false},
    {id(3, 6), "Center of the pupil of right eye", R, id(3, 5), false},
    {id(3, 7), "Left corner of left eye (outer)", L, id(3, 12), false},
    {id(3, 8), "Left corner of right eye (inner)", R, id(3, 11), false},
    {id(3, 9), "Center of lower outer left eyelid", L, id(3, 10), false},
    {id(3, 10), "Center of lower outer right eyelid", R, id(3, 9), false},
    {id(3, 11), "Right corner of left eye (inner)", L, id(3, 8), false},
    {id(3, 12), "Right corner of right eye (outer)", R, id(3, 7), false},
    {id(3, 13), "Center of upper outer left eyelid", L, id(3, 14), false},
    {id(3, 14), "Center of upper outer right eyelid", R, id(3, 13), false},

    {id(4, 1), "Right corner of left eyebrow (inner)", L, id(4, 2), false},
    {id(4, 2), "Left corner of right eyebrow (inner)", R, id(4, 1), false},
    {id(4, 3), "Uppermost point of the left eyebrow", L, id(4, 4), false},
    {id(4, 4), "Uppermost point of the right eyebrow", R, id(4, 3), false},
    {id(4, 5), "Left corner of left eyebrow (outer)", L, id(4, 6), false},
    {id(4, 6), "Right corner of right eyebrow (outer)", R, id(4, 5), false},

    {id(5, 1), "Center of the left cheek", L, id(5, 2), false},
    {id(5, 2), "Center of the right cheek", R, id(5, 1), false},
    {id(5, 3), "Left cheek bone", L, id(5, 4), false},
    {id(5, 4), "Right cheek bone", R, id(5, 3), false},

    {id(6, 1), "Tip of the tongue", C, id(6, 1), true},
    {id(6, 2), "Center of the tongue body", C, id(6, 2), true},
    {id(6, 3), "Left border of the tongue", L, id(6, 4), true},
    {id(6, 4), "Right border of the tongue", R, id(6, 3), true},

    {id(7, 1), "Top of spine (center of head rotation)", C, id(7, 1), false},

    {id(8, 1), "Middle point of outer upper lip contour", C, id(8, 1), false},
    {id(8, 2), "Middle point of outer lower lip contour", C, id(8, 2), false},
    {id(8, 3), "Left corner of outer lip contour", L, id(8, 4), false},
    {id(8, 4), "Right corner of outer lip contour", R, id(8, 3), false},
    {id(8, 5), "Midpoint between 8.3 and 8.1 in outer upper lip contour (left)", L, id(8, 6), false},
    {id(8, 6), "Midpoint between 8.4 and 8.1 in outer upper lip contour (right)", R, id(8, 5), false},
    {id(8, 7), "Midpoint between 8.3 and 8.2 in outer lower lip contour (left)", L, id(8, 8), false},
    {id(8, 8), "Midpoint between 8.4 and 8.2 in outer lower lip contour (right)", R, id(8, 7), false},
    {id(8, 9), "Right high point of Cupid's bow", R, id(8, 10), false},
    {id(8, 10), "Left high point of Cupid's bow", L, id(8, 9), false},

    {id(9, 1), "Left nostril border", L, id(9, 2), false},
    {id(9, 2), "Right nostril border", R, id(9, 1), false},
    {id(9, 3), "Nose tip", C, id(9, 3), false},
    {id(9, 4), "Bottom right edge of nose", R, id(9, 5), false},
    {id(9, 5), "Bottom left edge of nose", L, id(9, 4), false},
    {id(9, 6), "Right upper edge of nose bone", R, id(9, 7), false},
    {id(9, 7), "Left upper edge of nose bone", L, id(9, 6), false},
    {id(9, 8), "Top of the upper teeth, middle", C, id(9, 8), true},
    {id(9, 9), "Bottom of the lower teeth, middle", C, id(9, 9), true},
    {id(9, 10), "Bottom of the upper teeth, middle", C, id(9, 10), true},
    {id(9, 11), "Top of the lower teeth, middle", C, id(9, 11), true},
    {id(9, 12), "Middle lower edge of nose bone (or nose bump)", C, id(9, 12), false},
    {id(9, 13), "Left lower edge of nose bone", L, id(9, 14), false},
    {id(9, 14), "Right lower edge of nose bone", R, id(9, 13), false},
    {id(9, 15), "Bottom middle edge of nose", C, id(9, 15), false},

    {id(10, 1), "Top of left ear", L, id(10, 2), true},
    {id(10, 2), "Top of right ear", R, id(10, 1), true},
    {id(10, 3), "Back of left ear", L, id(10, 4), true},
    {id(10, 4), "Back of right ear", R, id(10, 3), true},
    {id(10, 5), "Bottom of left ear lobe", L, id(10, 6), true},
    {id(10, 6), "Bottom of right ear lobe", R, id(10, 5), true},
    {id(10, 7), "Lower contact point between left lobe and face", L, id(10, 8), true},
    {id(10, 8), "Lower contact point between right lobe and face", R, id(10, 7), true},
    {id(10, 9), "Upper contact point between left ear and face", L, id(10, 10), false},
    {id(10, 10), "Upper contact point between right ear and face", R, id(10, 9), false},

    {id(11, 1), "Middle border between hair and forehead", C, id(11, 1), false},
    {id(11, 2), "Right border between hair and forehead", R, id(11, 3), false},
    {id(11, 3), "Left border between hair and forehead", L, id(11, 2), false},
    {id(11, 4), "Top of skull", C, id(11, 4), false},
    {id(11, 5), "Hair thickness over 11.4", C, id(11, 5), false},
    {id(11, 6), "Back of skull", C, id(11, 6), false},
}};

constexpr std::array<int, 10> group_offsets() {
  std::array<int, 10> off{};
  int acc = 0;
  for (size_t g = 0; g < kFdpGroupSizes.size(); ++g) {
    off[g] = acc;
    acc += kFdpGroupSizes[g];
  }
  return off;
}
constexpr std::array<int, 10> kOffsets = group_offsets();

// The table must list every point once, in dense-index order.
constexpr bool table_is_dense() {
  for (int g = 2; g <= 11; ++g)
    for (int i = 1; i <= kFdpGroupSizes[g - 2]; ++i) {
      const FdpInfo& row = kTable[kOffsets[g - 2] + i - 1];
      if (row.id.group != g || row.id.index != i) return false;
    }
  return true;
}
static_assert(table_is_dense(), "FDP table out of order");

bool parse_int(std::string_view s, int& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && p == s.data() + s.size();
}

}  // namespace

bool FdpId::valid() const {
  return group >= 2 && group <= 11 && index >= 1 && index <= kFdpGroupSizes[group - 2];
}

int FdpId::dense_index() const {
  if (!valid()) throw Error("FDP id " + to_string() + " is not a standard feature point");
  return kOffsets[group - 2] + index - 1;
}

FdpId FdpId::from_dense_index(int dense_index) {
  if (dense_index < 0 || dense_index >= kFdpCount)
    throw Error("FDP dense index " + std::to_string(dense_index) + " is outside 0..83");
  return kTable[static_cast<size_t>(dense_index)].id;
}

std::string FdpId::to_string() const { return std::to_string(group) + "." + std::to_string(index); }

std::optional<FdpId> find_fdp(std::string_view text) {
  const auto dot = text.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  int g = 0;
  int i = 0;
  if (!parse_int(text.substr(0, dot), g) || !parse_int(text.substr(dot + 1), i)) return std::nullopt;
  if (g < 0 || g > 255 || i < 0 || i > 255) return std::nullopt;
  const FdpId fid{static_cast<uint8_t>(g), static_cast<uint8_t>(i)};
  if (!fid.valid()) return std::nullopt;
  return fid;
}

FdpId FdpId::parse(std::string_view text) {
  if (auto f = find_fdp(text)) return *f;
  throw Error("'" + std::string(text) + "' is not an MPEG-4 FDP id (expected group.index, 2.1 .. 11.6)");
}

std::span<const FdpInfo, kFdpCount> fdp_table() { return kTable; }

const FdpInfo& fdp(FdpId fid) { return kTable[static_cast<size_t>(fid.dense_index())]; }
const FdpInfo& fdp(std::string_view text) { return fdp(FdpId::parse(text)); }

FdpId mirror(FdpId fid) { return fdp(fid).partner; }

}  // namespace faceover::mpeg4
