#include "faceover/mpeg4/fapu.h"

#include <cmath>
#include <string>

#include "faceover/support/error.h"

namespace faceover::mpeg4 {

double Fapu::unit(FapUnit u) const {
  switch (u) {
    case FapUnit::ES: return es;
    case FapUnit::IRISD: return irisd;
    case FapUnit::ENS: return ens;
    case FapUnit::MNS: return mns;
    case FapUnit::MW: return mw;
    case FapUnit::AU: return kAngleUnitRad;
    case FapUnit::None: break;
  }
  throw Error("FAP unit 'na' has no size (FAPs 1 and 2 are high-level parameters)");
}

std::array<float, 5> Fapu::as_array() const {
  return {static_cast<float>(es), static_cast<float>(irisd), static_cast<float>(ens),
          static_cast<float>(mns), static_cast<float>(mw)};
}

bool Fapu::valid() const { return es > 0 && irisd > 0 && ens > 0 && mns > 0 && mw > 0; }

void FdpPositions::set(FdpId id, const Eigen::Vector3d& position) {
  const int i = id.dense_index();
  position_[static_cast<size_t>(i)] = position;
  present_.set(static_cast<size_t>(i));
}

bool FdpPositions::has(FdpId id) const { return id.valid() && present_.test(static_cast<size_t>(id.dense_index())); }

const Eigen::Vector3d& FdpPositions::at(FdpId id) const {
  if (!has(id)) throw Error("FDP " + id.to_string() + " (" + std::string(fdp(id).description) + ") is not placed");
  return position_[static_cast<size_t>(id.dense_index())];
}

std::optional<Eigen::Vector3d> FdpPositions::find(FdpId id) const {
  if (!has(id)) return std::nullopt;
  return position_[static_cast<size_t>(id.dense_index())];
}

namespace {

double positive(double v, const char* what) {
  const double a = std::abs(v);
  if (!(a > 0) || !std::isfinite(a))
    throw Error(std::string("FAPU ") + what + " measures " + std::to_string(v) + " on the neutral face; it must be non-zero");
  return a;
}

FdpId P(int g, int i) { return FdpId{static_cast<uint8_t>(g), static_cast<uint8_t>(i)}; }

}  // namespace

Fapu fapu_from_neutral(const FdpPositions& n) {
  Fapu f;
  const auto& lp = n.at(P(3, 5));
  const auto& rp = n.at(P(3, 6));
  f.es = positive(lp.x() - rp.x(), "ES0 (3.5.x - 3.6.x)") / 1024.0;
  if (n.has(P(3, 1)) && n.has(P(3, 3)))
    f.irisd = positive(n.at(P(3, 1)).y() - n.at(P(3, 3)).y(), "IRISD0 (3.1.y - 3.3.y)") / 1024.0;
  else
    f.irisd = positive(n.at(P(3, 2)).y() - n.at(P(3, 4)).y(), "IRISD0 (3.2.y - 3.4.y)") / 1024.0;
  const auto& nose = n.at(P(9, 15));
  f.ens = positive(lp.y() - nose.y(), "ENS0 (3.5.y - 9.15.y)") / 1024.0;
  f.mns = positive(nose.y() - n.at(P(2, 2)).y(), "MNS0 (9.15.y - 2.2.y)") / 1024.0;
  if (n.has(P(8, 3)) && n.has(P(8, 4)))
    f.mw = positive(n.at(P(8, 3)).x() - n.at(P(8, 4)).x(), "MW0 (8.3.x - 8.4.x)") / 1024.0;
  else
    f.mw = positive(n.at(P(2, 4)).x() - n.at(P(2, 5)).x(), "MW0 (2.4.x - 2.5.x)") / 1024.0;
  return f;
}

FapUnit extended_unit(FdpId point, Axis axis) {
  if (auto n = fap_for(point, axis)) return fap(*n).unit;
  for (const FapInfo& f : fap_table())
    if (f.fdp == point && f.kind == FapKind::Translation) return f.unit;
  switch (point.group) {
    case 2: case 6: case 8: return FapUnit::MNS;
    case 3: return FapUnit::IRISD;
    case 9: return point.index >= 8 && point.index <= 11 ? FapUnit::MNS : FapUnit::ENS;  // teeth
    default: return FapUnit::ENS;
  }
}

}  // namespace faceover::mpeg4
