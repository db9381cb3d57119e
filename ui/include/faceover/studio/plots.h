// faceover/studio/plots.h — the small QPainter displays the screens share: a scrolling
// time plot (values, optionally against a threshold), a pose gauge and the AU response
// curve. Plain QPainter keeps the application on qt6-base alone.
//
// Threading: GUI thread only.
#pragma once

#include <QColor>
#include <QImage>
#include <QString>
#include <QWidget>

#include <cstddef>
#include <deque>
#include <vector>

#include "faceover/anim/au_overrides.h"

namespace faceover::studio {

/// Colour k of the screens' palette (eight, repeating).
QColor series_colour(std::size_t k);
/// The colour AU `facs` (2, 4, 6, 9, 12, 16, 20, 26) is drawn in on every screen.
QColor au_colour(int facs);

/// A strip chart of the last `capacity` samples of one or more series, newest at the
/// right. A series may carry a threshold drawn as a dashed line of the same colour.
class ScrollingPlot : public QWidget {
  Q_OBJECT
 public:
  ScrollingPlot(const QString& title, double y_min, double y_max, QWidget* parent = nullptr, int capacity = 250);
  int add_series(const QString& name, const QColor& colour, bool with_threshold = false);
  void push(int series, double value, double threshold = 0);
  void set_range(double y_min, double y_max);
  /// Grows the range to the data seen (keeps y_min).
  void set_auto_range(bool on) { auto_range_ = on; }
  [[nodiscard]] int samples(int series) const { return static_cast<int>(series_.at(static_cast<size_t>(series)).values.size()); }
  [[nodiscard]] double last(int series) const { return series_.at(static_cast<size_t>(series)).values.back(); }
  QSize sizeHint() const override { return {320, 90}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  struct Series {
    QString name;
    QColor colour;
    bool with_threshold = false;
    std::deque<double> values, thresholds;
  };
  QString title_;
  double y_min_, y_max_;
  bool auto_range_ = false;
  int capacity_;
  std::vector<Series> series_;
};

/// A half-dial showing an angle (radians) within ±range.
class PoseGauge : public QWidget {
  Q_OBJECT
 public:
  PoseGauge(const QString& title, double range_rad, QWidget* parent = nullptr);
  void set_value(double rad);
  [[nodiscard]] double value() const { return value_; }
  QSize sizeHint() const override { return {130, 90}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  QString title_;
  double range_, value_ = 0;
};

/// y = response(x) over 0..1 for one AU's override, with the identity for reference.
class CurvePlot : public QWidget {
  Q_OBJECT
 public:
  explicit CurvePlot(QWidget* parent = nullptr);
  void set_response(const faceover::anim::AuResponse& r);
  QSize sizeHint() const override { return {90, 70}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  faceover::anim::AuResponse response_;
};

/// A picture scaled to fit (the camera feed, the eye templates), with a caption.
class ImageView : public QWidget {
  Q_OBJECT
 public:
  explicit ImageView(const QString& caption = {}, QWidget* parent = nullptr);
  void set_image(const QImage& image);
  void set_caption(const QString& caption);
  [[nodiscard]] const QImage& image() const { return image_; }
  QSize sizeHint() const override { return {400, 300}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  QImage image_;
  QString caption_;
};

}  // namespace faceover::studio
