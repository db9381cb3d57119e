#include "faceover/studio/overrides_page.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>


#include "faceover/anim/dynamics.h"
#include "faceover/studio/plots.h"
#include "faceover/studio/tracking_session.h"

namespace faceover::studio {
namespace {

constexpr double kFps = 25.0;  // the delay shown is at the studio's 25 fps

QDoubleSpinBox* spin(QWidget* parent, double lo, double hi, double value, double step) {
  auto* s = new QDoubleSpinBox(parent);
  s->setRange(lo, hi);
  s->setDecimals(2);
  s->setSingleStep(step);
  s->setValue(value);
  return s;
}

}  // namespace

OverridesPage::OverridesPage(TrackingSession* session, QWidget* parent) : QWidget(parent), session_(session) {
  auto* grid = new QGridLayout;
  const char* headers[] = {"AU", "mute", "gain", "offset", "gamma", "own rise", "rise s", "FIR delay", "curve (x → y)"};
  for (int c = 0; c < 9; ++c) grid->addWidget(new QLabel(QString("<b>%1</b>").arg(headers[c]), this), 0, c);
  const faceover::anim::DynamicsConfig defaults;
  for (int i = 0; i < faceover::anim::kTrackedAuCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const int row = i + 1;
    mute_[k] = new QCheckBox(this);
    gain_[k] = spin(this, 0, 10, 1, 0.05);
    offset_[k] = spin(this, -1, 1, 0, 0.01);
    gamma_[k] = spin(this, 0.05, 10, 1, 0.05);
    own_rise_[k] = new QCheckBox(this);
    rise_[k] = spin(this, 0, 5, defaults.rise_s[faceover::anim::channel_index(faceover::anim::au_channel(i))], 0.01);
    delay_[k] = new QLabel(this);
    curve_[k] = new CurvePlot(this);
    curve_[k]->setFixedSize(64, 40);
    grid->addWidget(new QLabel(QString("AU%1").arg(faceover::anim::kTrackedAus[k]), this), row, 0);
    grid->addWidget(mute_[k], row, 1);
    grid->addWidget(gain_[k], row, 2);
    grid->addWidget(offset_[k], row, 3);
    grid->addWidget(gamma_[k], row, 4);
    grid->addWidget(own_rise_[k], row, 5);
    grid->addWidget(rise_[k], row, 6);
    grid->addWidget(delay_[k], row, 7);
    grid->addWidget(curve_[k], row, 8);
    connect(mute_[k], &QCheckBox::toggled, this, &OverridesPage::changed);
    connect(own_rise_[k], &QCheckBox::toggled, this, &OverridesPage::changed);
    for (QDoubleSpinBox* s : {gain_[k], offset_[k], gamma_[k], rise_[k]})
      connect(s, &QDoubleSpinBox::valueChanged, this, &OverridesPage::changed);
  }
  cap_on_ = new QCheckBox("cap the chain's latency at", this);
  cap_ = new QSpinBox(this);
  cap_->setRange(0, 60);
  cap_->setValue(defaults.max_latency_frames);
  cap_->setSuffix(" frames");
  latency_ = new QLabel(this);
  connect(cap_on_, &QCheckBox::toggled, this, &OverridesPage::changed);
  connect(cap_, &QSpinBox::valueChanged, this, &OverridesPage::changed);
  auto* cap_row = new QHBoxLayout;
  cap_row->addWidget(cap_on_);
  cap_row->addWidget(cap_);
  cap_row->addWidget(latency_, 1);

  auto* load = new QPushButton("Load from profile…", this);
  auto* save = new QPushButton("Save into profile…", this);
  auto* reset = new QPushButton("Reset all", this);
  connect(load, &QPushButton::clicked, this, [this] {
    if (auto p = QFileDialog::getOpenFileName(this, "Actor profile", {}, "Actor profile (*.json)"); !p.isEmpty()) load_from_profile(p);
  });
  connect(save, &QPushButton::clicked, this, [this] {
    if (auto p = QFileDialog::getOpenFileName(this, "Actor profile to update", {}, "Actor profile (*.json)"); !p.isEmpty())
      save_to_profile(p);
  });
  connect(reset, &QPushButton::clicked, this, [this] { set_overrides({}); });
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(load);
  buttons->addWidget(save);
  buttons->addWidget(reset);
  buttons->addStretch();
  auto* v = new QVBoxLayout(this);
  auto* intro = new QLabel("Per-AU overrides, applied before the FIR: y = 1 − (1 − max(x + offset, 0)·gain)^gamma. "
                          "The plugin applies the saved ones from the next tick after its 'profile' parameter is set; "
                          "faceover-animate --profile applies them offline.",
                          this);
  intro->setWordWrap(true);
  v->addWidget(intro);
  v->addLayout(grid);
  v->addLayout(cap_row);
  v->addLayout(buttons);
  v->addStretch();
  v->addWidget(line_.label());
  changed();
}

faceover::anim::AuOverrides OverridesPage::overrides() const {
  faceover::anim::AuOverrides o;
  for (size_t k = 0; k < o.au.size(); ++k) {
    auto& r = o.au[k];
    r.mute = mute_[k]->isChecked();
    r.gain = gain_[k]->value();
    r.offset = offset_[k]->value();
    r.gamma = gamma_[k]->value();
    if (own_rise_[k]->isChecked()) r.rise_s = rise_[k]->value();
  }
  if (cap_on_->isChecked()) o.max_latency_frames = cap_->value();
  return o;
}

void OverridesPage::set_overrides(const faceover::anim::AuOverrides& o) {
  updating_ = true;
  const faceover::anim::DynamicsConfig defaults;
  for (size_t k = 0; k < o.au.size(); ++k) {
    const auto& r = o.au[k];
    mute_[k]->setChecked(r.mute);
    gain_[k]->setValue(r.gain);
    offset_[k]->setValue(r.offset);
    gamma_[k]->setValue(r.gamma);
    own_rise_[k]->setChecked(r.rise_s.has_value());
    rise_[k]->setValue(r.rise_s.value_or(defaults.rise_s[faceover::anim::channel_index(faceover::anim::au_channel(static_cast<int>(k)))]));
  }
  cap_on_->setChecked(o.max_latency_frames.has_value());
  cap_->setValue(o.max_latency_frames.value_or(defaults.max_latency_frames));
  updating_ = false;
  changed();
}

void OverridesPage::set_muted(int facs, bool muted) {
  if (auto i = faceover::anim::tracked_au_index(facs)) mute_[static_cast<size_t>(*i)]->setChecked(muted);
}

QString OverridesPage::delay_text(int index) const { return delay_[static_cast<size_t>(index)]->text(); }

void OverridesPage::changed() {
  if (updating_) return;
  const auto o = overrides();
  const int latency = o.chain_latency_frames(kFps);
  for (int i = 0; i < faceover::anim::kTrackedAuCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    rise_[k]->setEnabled(own_rise_[k]->isChecked());
    const int natural = o.natural_delay_frames(i, kFps);
    delay_[k]->setText(natural > latency ? QString("%1 frames (wants %2)").arg(latency).arg(natural)
                                         : QString("%1 frames").arg(natural));
    curve_[k]->set_response(o.au[k]);
  }
  latency_->setText(QString("chain latency: %1 frames = %2 ms at 25 fps (the video is delayed to match)")
                        .arg(latency)
                        .arg(latency * 40));
  if (session_) session_->set_overrides(o);
}

void OverridesPage::tell(const QString& message, bool error) {
  line_.tell(message, error);
  emit status(message);
}

bool OverridesPage::save_to_profile(const QString& path) {
  try {
    faceover::anim::save_au_overrides(path.toStdString(), overrides());
  } catch (const std::exception& e) {
    tell(QString("overrides not saved: %1").arg(e.what()), true);
    return false;
  }
  tell("overrides saved into " + path, false);
  return true;
}

bool OverridesPage::load_from_profile(const QString& path) {
  try {
    set_overrides(faceover::anim::load_au_overrides(path.toStdString()));
  } catch (const std::exception& e) {
    tell(QString("overrides refused: %1").arg(e.what()), true);
    return false;
  }
  tell("overrides loaded from " + path, false);
  return true;
}

}  // namespace faceover::studio
