// faceover/studio/monitor_page.h — screen 5: the live monitor. The camera with the
// tracker's feedback (eyes, head sides, regions, mouth outline, an icon per active AU,
// confidence), yaw/pitch/roll gauges, scrolling plots of the chain's AU outputs and of
// selected FAPs, the dropped-frame / latency / timecode read-outs, and the avatar
// preview posed by the chain's FAPs (puppet::Deformer + render, as the plugin draws it).
//
// It shows the TrackingSession the calibration screen opened (one camera, one tracker).
// The avatar comes from a package (load_avatar(), or the one the build screen saved).
//
// Threading: GUI thread only.
#pragma once

#include <QWidget>

#include <array>

#include "faceover/studio/tracking_session.h"

class QLabel;

#include "faceover/studio/operator_line.h"

namespace faceover::studio {

class AvatarPreview;
class ImageView;
class PoseGauge;
class ScrollingPlot;

class MonitorPage : public QWidget {
  Q_OBJECT
 public:
  explicit MonitorPage(TrackingSession* session, QWidget* parent = nullptr);

  bool load_avatar(const QString& package_dir);
  [[nodiscard]] QString readout_text() const;
  [[nodiscard]] int reports_seen() const { return reports_; }
  AvatarPreview* preview() { return preview_; }
  [[nodiscard]] QString last_message() const { return line_.last_message(); }

  /// The FAPs plotted: 3 open_jaw, 5 raise_b_midlip, 6 stretch_l_cornerlip, 53 stretch_l_cornerlip_o.
  static constexpr std::array<int, 4> kPlottedFaps = {3, 5, 6, 53};

 /// Shows one session report (the session's report signal is connected to it).
  void show_report(const SessionReport& r);

 signals:
  void status(const QString& message);

 private:

  TrackingSession* session_;
  ImageView* feed_ = nullptr;
  std::array<PoseGauge*, 3> gauges_{};
  ScrollingPlot* aus_ = nullptr;
  ScrollingPlot* faps_ = nullptr;
  ScrollingPlot* pose_faps_ = nullptr;
  QLabel* readout_ = nullptr;
  AvatarPreview* preview_ = nullptr;
  int reports_ = 0;
  OperatorLine line_{this, "monitor"};
};

}  // namespace faceover::studio
