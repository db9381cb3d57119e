#include "faceover/studio/plots.h"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "faceover/anim/track_sample.h"

namespace faceover::studio {

QColor series_colour(std::size_t k) {
  static const QColor kPalette[] = {QColor(255, 170, 60), QColor(255, 100, 100), QColor(120, 200, 255),
                                    QColor(190, 130, 255), QColor(255, 220, 90),  QColor(120, 240, 160),
                                    QColor(90, 230, 230),  QColor(255, 120, 220)};
  return kPalette[k % std::size(kPalette)];
}

QColor au_colour(int facs) {
  const auto idx = faceover::anim::tracked_au_index(facs);
  return series_colour(idx ? static_cast<std::size_t>(*idx) : 0);
}

ScrollingPlot::ScrollingPlot(const QString& title, double y_min, double y_max, QWidget* parent, int capacity)
    : QWidget(parent), title_(title), y_min_(y_min), y_max_(y_max), capacity_(capacity) {
  setMinimumSize(200, 70);
}

int ScrollingPlot::add_series(const QString& name, const QColor& colour, bool with_threshold) {
  series_.push_back({name, colour, with_threshold, {}, {}});
  return static_cast<int>(series_.size()) - 1;
}

void ScrollingPlot::set_range(double y_min, double y_max) {
  y_min_ = y_min;
  y_max_ = y_max;
  update();
}

void ScrollingPlot::push(int series, double value, double threshold) {
  Series& s = series_.at(static_cast<size_t>(series));
  s.values.push_back(value);
  s.thresholds.push_back(threshold);
  while (static_cast<int>(s.values.size()) > capacity_) {
    s.values.pop_front();
    s.thresholds.pop_front();
  }
  if (auto_range_ && std::isfinite(value)) y_max_ = std::max({y_max_, value * 1.1, s.with_threshold ? threshold * 1.3 : 0.0});
  update();
}

void ScrollingPlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(24, 26, 30));
  const QRectF area = QRectF(rect()).adjusted(4, 16, -4, -4);
  p.setPen(QColor(70, 74, 80));
  p.drawRect(area);
  auto y_of = [&](double v) { return area.bottom() - (std::clamp(v, y_min_, y_max_) - y_min_) / (y_max_ - y_min_) * area.height(); };
  auto x_of = [&](size_t i, size_t n) { return area.right() - double(n - 1 - i) / double(capacity_ - 1) * area.width(); };
  QString legend = title_;
  for (const Series& s : series_) {
    const size_t n = s.values.size();
    if (n >= 2) {
      QPainterPath path;
      for (size_t i = 0; i < n; ++i) {
        const QPointF pt(x_of(i, n), y_of(s.values[i]));
        if (i == 0) path.moveTo(pt);
        else path.lineTo(pt);
      }
      p.setPen(QPen(s.colour, 1.4));
      p.drawPath(path);
      if (s.with_threshold) {
        QPainterPath t;
        for (size_t i = 0; i < n; ++i) {
          const QPointF pt(x_of(i, n), y_of(s.thresholds[i]));
          if (i == 0) t.moveTo(pt);
          else t.lineTo(pt);
        }
        p.setPen(QPen(s.colour.lighter(150), 1, Qt::DashLine));
        p.drawPath(t);
      }
    }
    if (n > 0) {
      legend += QString("   %1 %2").arg(s.name).arg(s.values.back(), 0, 'g', 3);
      if (s.with_threshold) legend += QString(" / %1").arg(s.thresholds.back(), 0, 'g', 3);
    }
  }
  p.setPen(QColor(220, 220, 220));
  QFont f = font();
  f.setPointSizeF(8);
  p.setFont(f);
  p.drawText(QRectF(6, 1, width() - 12, 14), Qt::AlignLeft | Qt::AlignVCenter, legend);
}

PoseGauge::PoseGauge(const QString& title, double range_rad, QWidget* parent)
    : QWidget(parent), title_(title), range_(range_rad) {
  setMinimumSize(110, 80);
}

void PoseGauge::set_value(double rad) {
  value_ = rad;
  update();
}

void PoseGauge::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(24, 26, 30));
  const double r = std::min(width() / 2.0 - 8, height() - 28.0);
  const QPointF c(width() / 2.0, height() - 14.0);
  p.setPen(QPen(QColor(90, 94, 100), 2));
  p.drawArc(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r), 0, 180 * 16);
  for (double t = -1; t <= 1.001; t += 0.25) {
    const double a = M_PI / 2 - t * M_PI / 2;
    p.drawLine(c + QPointF(std::cos(a), -std::sin(a)) * (r - 5), c + QPointF(std::cos(a), -std::sin(a)) * r);
  }
  const double t = std::clamp(value_ / range_, -1.0, 1.0);
  const double a = M_PI / 2 - t * M_PI / 2;
  p.setPen(QPen(std::abs(value_) > range_ ? QColor(255, 90, 90) : QColor(90, 220, 255), 3));
  p.drawLine(c, c + QPointF(std::cos(a), -std::sin(a)) * (r - 3));
  p.setPen(QColor(220, 220, 220));
  p.drawText(QRectF(0, 0, width(), 14), Qt::AlignCenter, QString("%1 %2°").arg(title_).arg(value_ * 180 / M_PI, 0, 'f', 1));
}

CurvePlot::CurvePlot(QWidget* parent) : QWidget(parent) { setMinimumSize(70, 50); }

void CurvePlot::set_response(const faceover::anim::AuResponse& r) {
  response_ = r;
  update();
}

void CurvePlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(24, 26, 30));
  const QRectF a = QRectF(rect()).adjusted(3, 3, -3, -3);
  p.setPen(QPen(QColor(80, 80, 80), 1, Qt::DotLine));
  p.drawLine(a.bottomLeft(), a.topRight());
  QPainterPath path;
  for (int i = 0; i <= 50; ++i) {
    const double x = i / 50.0;
    const double y = response_.apply(x);
    const QPointF pt(a.left() + x * a.width(), a.bottom() - y * a.height());
    if (i == 0) path.moveTo(pt);
    else path.lineTo(pt);
  }
  p.setPen(QPen(response_.mute ? QColor(255, 90, 90) : QColor(120, 230, 120), 1.6));
  p.drawPath(path);
}

ImageView::ImageView(const QString& caption, QWidget* parent) : QWidget(parent), caption_(caption) { setMinimumSize(60, 40); }

void ImageView::set_image(const QImage& image) {
  image_ = image;
  update();
}

void ImageView::set_caption(const QString& caption) {
  caption_ = caption;
  update();
}

void ImageView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(18, 18, 20));
  if (!image_.isNull()) {
    const double s = std::min(width() / double(image_.width()), (height() - (caption_.isEmpty() ? 0 : 14)) / double(image_.height()));
    const QSizeF sz(image_.width() * s, image_.height() * s);
    p.setRenderHint(QPainter::SmoothPixmapTransform);
    p.drawImage(QRectF(QPointF((width() - sz.width()) / 2, 0), sz), image_);
  }
  if (!caption_.isEmpty()) {
    p.setPen(QColor(210, 210, 210));
    p.drawText(QRectF(0, height() - 14, width(), 14), Qt::AlignCenter, caption_);
  }
}

}  // namespace faceover::studio
