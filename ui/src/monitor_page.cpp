#include "faceover/studio/monitor_page.h"

#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QVBoxLayout>


#include <cmath>

#include "faceover/anim/track_sample.h"
#include "faceover/model/package.h"
#include "faceover/studio/avatar_preview.h"
#include "faceover/studio/plots.h"

namespace faceover::studio {

MonitorPage::MonitorPage(TrackingSession* session, QWidget* parent) : QWidget(parent), session_(session) {
  feed_ = new ImageView("camera + tracker feedback", this);
  const char* names[] = {"yaw", "pitch", "roll"};
  for (size_t i = 0; i < 3; ++i) gauges_[i] = new PoseGauge(names[i], 30 * M_PI / 180, this);
  aus_ = new ScrollingPlot("AU outputs (after overrides and FIR)", 0, 1, this);
  for (size_t i = 0; i < faceover::anim::kTrackedAus.size(); ++i)
    aus_->add_series(QString("AU%1").arg(faceover::anim::kTrackedAus[i]), au_colour(faceover::anim::kTrackedAus[i]));
  faps_ = new ScrollingPlot("FAPs (FAPU)", -200, 600, this);
  faps_->set_auto_range(true);
  for (size_t i = 0; i < kPlottedFaps.size(); ++i) faps_->add_series(QString("FAP%1").arg(kPlottedFaps[i]), series_colour(i + 3));
  pose_faps_ = new ScrollingPlot("FAP 48-50 head pitch/yaw/roll (1e-5 rad)", -50000, 50000, this);
  for (int n = 48; n <= 50; ++n) pose_faps_->add_series(QString("FAP%1").arg(n), series_colour(static_cast<std::size_t>(n - 48)));
  readout_ = new QLabel(this);
  readout_->setStyleSheet("font-family: monospace;");
  preview_ = new AvatarPreview(this, 320);
  auto* load = new QPushButton("Load avatar…", this);
  connect(load, &QPushButton::clicked, this, [this] {
    if (auto d = QFileDialog::getExistingDirectory(this, "Avatar package"); !d.isEmpty()) load_avatar(d);
  });

  auto* gauges = new QHBoxLayout;
  for (auto* g : gauges_) gauges->addWidget(g);
  auto* left = new QVBoxLayout;
  left->addWidget(feed_, 3);
  left->addLayout(gauges, 1);
  left->addWidget(readout_);
  auto* mid = new QVBoxLayout;
  mid->addWidget(aus_, 1);
  mid->addWidget(faps_, 1);
  mid->addWidget(pose_faps_, 1);
  auto* right = new QVBoxLayout;
  right->addWidget(preview_, 1);
  right->addWidget(load);
  auto* body = new QHBoxLayout;
  body->addLayout(left, 3);
  body->addLayout(mid, 3);
  body->addLayout(right, 2);
  auto* v = new QVBoxLayout(this);
  v->addLayout(body, 1);
  v->addWidget(line_.label());
  connect(session_, &TrackingSession::report, this, &MonitorPage::show_report);
  connect(preview_, &AvatarPreview::error, this, [this](const QString& m) {
    line_.show(m);
    emit status(m);
  });
  readout_->setText("no camera: open one on the calibration screen");
}

bool MonitorPage::load_avatar(const QString& dir) {
  try {
    const auto pkg = faceover::model::load_package(dir.toStdString());
    preview_->set_avatar(pkg);
  } catch (const std::exception& e) {
    line_.tell(QString("avatar not loaded: %1").arg(e.what()), true);
    return false;
  }
  line_.tell("avatar: " + dir, false);
  return true;
}

QString MonitorPage::readout_text() const { return readout_->text(); }

void MonitorPage::show_report(const SessionReport& r) {
  ++reports_;
  feed_->set_image(r.feedback);
  gauges_[0]->set_value(r.yaw_rad);
  gauges_[1]->set_value(r.pitch_rad);
  gauges_[2]->set_value(r.roll_rad);
  for (size_t i = 0; i < faceover::anim::kTrackedAus.size(); ++i) {
    // SessionReport::aus is in the tracker's order; the plot's series in the chain's.
    for (const auto& a : r.aus)
      if (a.facs == faceover::anim::kTrackedAus[i]) aus_->push(static_cast<int>(i), a.output);
  }
  for (size_t i = 0; i < kPlottedFaps.size(); ++i) faps_->push(static_cast<int>(i), r.frame.fap[static_cast<size_t>(kPlottedFaps[i] - 1)]);
  for (int n = 48; n <= 50; ++n) pose_faps_->push(n - 48, r.frame.fap[static_cast<size_t>(n - 1)]);
  const QString age = r.capture_age_ms >= 0 ? QString("%1 ms").arg(r.capture_age_ms, 0, 'f', 1) : QString("n/a (file)");
  readout_->setText(QString("TC %1   %2   conf %3\n"
                            "dropped %4   latency: chain %5 fr (%6 ms), tracking %7 ms, capture→now %8   %9 fps")
                        .arg(r.timecode, r.status)
                        .arg(r.confidence, 0, 'f', 2)
                        .arg(r.dropped)
                        .arg(r.latency_frames)
                        .arg(r.fps > 0 ? r.latency_frames * 1000.0 / r.fps : 0.0, 0, 'f', 0)
                        .arg(r.processing_ms, 0, 'f', 1)
                        .arg(age)
                        .arg(r.fps, 0, 'f', 2));
  preview_->set_face(r.frame);
}

}  // namespace faceover::studio
