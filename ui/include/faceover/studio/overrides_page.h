// faceover/studio/overrides_page.h — screen 4: per-AU overrides (mute, gain, response
// curve y = 1 − (1 − max(x + offset, 0)·gain)^gamma, FIR rise time with the delay in
// frames it costs, and the chain's latency cap), faceover::anim::AuOverrides. Changes
// apply to the running session at once; save_to_profile() writes them into an actor
// profile's "au_overrides" key, which the plugin applies from the next tick after its
// `profile` parameter is set and faceover-animate --profile applies offline.
//
// Threading: GUI thread only.
#pragma once

#include <QWidget>

#include <array>

#include "faceover/anim/au_overrides.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

#include "faceover/studio/operator_line.h"

namespace faceover::studio {

class CurvePlot;
class TrackingSession;

class OverridesPage : public QWidget {
  Q_OBJECT
 public:
  explicit OverridesPage(TrackingSession* session, QWidget* parent = nullptr);

  [[nodiscard]] faceover::anim::AuOverrides overrides() const;
  void set_overrides(const faceover::anim::AuOverrides& overrides);
  /// Sets AU `facs` muted (the check box), as the operator would.
  void set_muted(int facs, bool muted);
  bool save_to_profile(const QString& path);
  bool load_from_profile(const QString& path);
  [[nodiscard]] QString last_message() const { return line_.last_message(); }
  [[nodiscard]] bool last_was_error() const { return line_.last_was_error(); }
  /// The delay label of AU index i ("3 frames").
  [[nodiscard]] QString delay_text(int index) const;

 signals:
  void status(const QString& message);

 private:
  void changed();
  void tell(const QString& message, bool error);

  TrackingSession* session_;
  bool updating_ = false;
  std::array<QCheckBox*, faceover::anim::kTrackedAuCount> mute_{};
  std::array<QDoubleSpinBox*, faceover::anim::kTrackedAuCount> gain_{}, offset_{}, gamma_{}, rise_{};
  std::array<QCheckBox*, faceover::anim::kTrackedAuCount> own_rise_{};
  std::array<QLabel*, faceover::anim::kTrackedAuCount> delay_{};
  std::array<CurvePlot*, faceover::anim::kTrackedAuCount> curve_{};
  QCheckBox* cap_on_ = nullptr;
  QSpinBox* cap_ = nullptr;
  QLabel* latency_ = nullptr;
  OperatorLine line_{this, "overrides"};
};

}  // namespace faceover::studio
