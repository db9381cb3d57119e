// faceover/studio/calibration_page.h — screen 3: calibration per actor. Opens the face
// camera (any capture spec), shows the live feed with the tracker's feedback, captures
// the neutral frame, shows the eye templates with nudge buttons to move them, plots each
// AU's score against its threshold, lets the operator set the wrinkle detectors'
// thresholds, the mouth AUs' (16, 20, 26) thresholds and the skin tolerance, and loads/saves the actor profile (the file the
// plugin's `profile` parameter and `faceover-track --profile` take).
//
// Threading: GUI thread; the camera and tracker run in TrackingSession's worker.
// Errors: the message line plus a non-modal dialog naming the file or camera.
#pragma once

#include <QWidget>

#include <array>

#include "faceover/studio/tracking_session.h"

class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;

#include "faceover/studio/operator_line.h"

namespace faceover::studio {

class ImageView;
class ScrollingPlot;

class CalibrationPage : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationPage(TrackingSession* session, QWidget* parent = nullptr);

  void open_camera(const QString& spec, bool pace = true);
  void close_camera();
  void capture_neutral();
  /// Applies the spin boxes' thresholds/c of detector `index` (0..4, profile.h order).
  void apply_detector(int index, double threshold, double c);
  void apply_skin_tolerance(double max_distance);
  /// The mouth AUs' thresholds (facs 16, 20 or 26; TrackingSession::set_mouth_threshold).
  void apply_mouth_threshold(int facs, double threshold);
  bool load_profile(const QString& path);
  bool save_profile(const QString& path);

  [[nodiscard]] QString last_message() const { return line_.last_message(); }
  [[nodiscard]] bool last_was_error() const { return line_.last_was_error(); }
  [[nodiscard]] const SessionReport& last_report() const { return last_; }
  ScrollingPlot* au_plot(int index) { return plots_[static_cast<size_t>(index)]; }
  /// The editor of a mouth AU's threshold (facs 16, 20 or 26), nullptr for another AU.
  /// AU26's follows the tracker's own calibration when that is lowered after an open
  /// neutral mouth (tracker.h MouthNeutral::Lowest), unless the operator has typed in it.
  QDoubleSpinBox* mouth_threshold_editor(int facs);

 signals:
  void status(const QString& message);
  void profile_saved(const QString& path);

 private:
  void on_report(const SessionReport& r);
  void tell(const QString& message, bool error);

  TrackingSession* session_;
  QLineEdit* spec_ = nullptr;
  ImageView* feed_ = nullptr;
  ImageView* left_ = nullptr;
  ImageView* right_ = nullptr;
  QLabel* readout_ = nullptr;
  std::array<ScrollingPlot*, faceover::tracker::kActionUnitCount> plots_{};
  std::array<QDoubleSpinBox*, faceover::tracker::kWrinkleDetectorCount> thresholds_{};
  std::array<QDoubleSpinBox*, faceover::tracker::kWrinkleDetectorCount> cs_{};
  QDoubleSpinBox* skin_ = nullptr;
  std::array<QDoubleSpinBox*, 3> mouth_{};  ///< AU16, AU20, AU26 (kMouthFacs)
  bool edits_loaded_ = false;
  double au26_shown_ = -1;  ///< the value this page last put in AU26's editor (as the editor holds it)
  SessionReport last_;
  OperatorLine line_{this, "calibration"};
};

}  // namespace faceover::studio
