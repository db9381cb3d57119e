// faceover/studio/tracking_session.h — the face camera, the tracker and the animation
// chain running off the GUI thread, for the calibration and monitor screens.
//
// One worker thread opens the camera (any faceover::capture spec: gige:, v4l2:, file:),
// tracks every frame it reads with faceover::tracker::FaceTracker, draws the tracker's
// feedback (paper Fig. 8), runs faceover::anim::AnimationChain once per frame (so the
// FAPs and the AU outputs are the plugin's), and posts a SessionReport to the GUI
// thread. Reports are coalesced: when the GUI is busy only the newest waits, so the
// worker never blocks on the window.
//
// Calibration edits (neutral recapture, eye template moves, detector thresholds, skin
// tolerance, a loaded profile, AU overrides) are queued and applied by the worker
// between frames; a new tracker is built from the edited ActorProfile, which is exactly
// what faceover-track and the plugin build from the saved file. The curve part of the AU
// overrides is applied to the running chain at once; FIR changes rebuild the chain.
//
// Errors: a camera that cannot be opened or fails mid-way stops the worker and
// failed(message naming the spec) is emitted; the profile learnt until then stays
// available (profile(), save_profile()). load_profile()/save_profile() return false
// with a message naming the file and the field.
// Threading: every public method is for the GUI thread.
#pragma once

#include <QImage>
#include <QObject>
#include <QString>

#include <array>
#include <atomic>
#include <memory>
#include <optional>

#include "faceover/anim/au_overrides.h"
#include "faceover/anim/fap_frame.h"
#include "faceover/tracker/profile.h"
#include "faceover/tracker/tracker.h"

namespace faceover::studio {

struct AuSample {
  int facs = 0;           ///< 2, 4, 6, 9, 12, 16, 20, 26
  double score = 0;       ///< the detector's measure this frame
  double threshold = 0;   ///< its threshold this frame (same units)
  int state = 0;          ///< 0/1
  float activation = 0;   ///< what the chain takes, 0..1
  float output = 0;       ///< the chain's filtered, overridden output, 0..1
};

struct SessionReport {
  uint64_t frames = 0;             ///< frames tracked since open
  uint64_t sequence = 0;           ///< the camera frame's sequence number
  QImage feedback;                 ///< the frame with the tracker's feedback drawn
  bool found = false;
  QString status;                  ///< "tracked", "searching", "lost", "bad frame"
  float confidence = 0;
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;  ///< the chain's (filtered) pose, MPEG-4 signs
  std::array<AuSample, faceover::tracker::kActionUnitCount> aus{};
  faceover::anim::FapFrame frame;  ///< the chain's tick: FAPs (FAP n at frame.fap[n-1]), extended set, pose
  QString timecode;                ///< the chain tick's timecode
  uint32_t latency_frames = 0;     ///< the chain's FIR delay
  double processing_ms = 0;        ///< capture read to report, this frame
  double capture_age_ms = -1;      ///< live cameras: now - capture time; -1 for file media time
  uint64_t dropped = 0;            ///< frames lost before tracking (sequence gaps, device/player drops)
  double fps = 0;                  ///< the source's nominal rate
  bool calibrated = false;         ///< templates and neutral head exist
  QImage left_template, right_template;  ///< the current eye templates (grey)
  double skin_tolerance = 0;       ///< SkinModel::max_distance (0 before calibration)
  /// The detectors the calibration page edits, in profile.h's order. AU12's row is the
  /// detector in force for AU12: with the tracker's default (Au12Source::LipCorners) the
  /// mouth corners' (ActorProfile::lip_corners, in eye separations; 0 until the corners
  /// have been read), with `au12=crows` the crow's-feet one.
  std::array<faceover::tracker::DetectorState, faceover::tracker::kWrinkleDetectorCount> detectors{};
  faceover::tracker::MouthAuThresholds mouth_aus;  ///< AU16/AU20 thresholds in force
  faceover::tracker::MouthCalibration mouth;       ///< AU26's open/close heights
};

class TrackingSession : public QObject {
  Q_OBJECT
 public:
  explicit TrackingSession(QObject* parent = nullptr);
  ~TrackingSession() override;

  /// Starts the worker on `spec`. `pace` plays lock-step files at their rate (the
  /// operator's view); without it a file runs as fast as it tracks (tests).
  void open(const QString& spec, bool pace = true);
  void close();
  [[nodiscard]] bool running() const;
  [[nodiscard]] QString spec() const { return spec_; }
  [[nodiscard]] uint64_t frames() const { return frames_->load(); }

  /// The next tracked frame becomes the neutral frame (templates, skin, neutral head).
  void recapture_neutral();
  /// Moves one eye's template centre by `delta_px` (camera pixels) on the neutral frame
  /// and recuts it there.
  void move_template(bool left_eye, QPointF delta_px);
  /// Detector i (AU 2, 4, 9, 12, 6 as profile.h orders them): threshold t and constant c.
  /// AU12's is the one in force (SessionReport::detectors): with the mouth corners, t and c
  /// are in eye separations and are refused until the corners have been read once.
  void set_detector(int index, double threshold, double c);
  void set_skin_tolerance(double max_distance);
  /// The mouth AUs' thresholds, saved in the profile (profile.h MouthAuThresholds and
  /// MouthCalibration), in eye separations: AU16 the pucker's height/width ratio, AU20
  /// the stretched width, AU26 the open height (its close height keeps its hysteresis
  /// gap below it). Other AUs are refused with a note.
  void set_mouth_threshold(int facs, double threshold);
  void set_overrides(const faceover::anim::AuOverrides& overrides);
  [[nodiscard]] const faceover::anim::AuOverrides& overrides() const { return overrides_; }

  /// Checks and loads an actor profile (its AU overrides too); the tracker restarts from
  /// it. False with the reason for a damaged or other-version profile.
  bool load_profile(const QString& path, QString* error);
  /// Saves the profile learnt so far with the current AU overrides in one atomic write of
  /// the JSON (after its PNGs): a failure leaves the old file, profile and overrides, whole.
  bool save_profile(const QString& path, QString* error);
  /// The newest profile the worker published (nullopt before calibration).
  [[nodiscard]] std::optional<faceover::tracker::ActorProfile> profile() const;

 signals:
  void report(const faceover::studio::SessionReport& report);
  void failed(const QString& message);
  void ended(const QString& message);

 private:
  struct Worker;
  void post(const std::function<void(Worker&)>& command);
  std::unique_ptr<Worker> worker_;
  QString spec_;
  faceover::anim::AuOverrides overrides_;
  std::optional<faceover::tracker::ActorProfile> pending_profile_;
  std::shared_ptr<std::atomic<uint64_t>> frames_ = std::make_shared<std::atomic<uint64_t>>(0);
};

}  // namespace faceover::studio

Q_DECLARE_METATYPE(faceover::studio::SessionReport)
