// faceover/studio/avatar_preview.h — an avatar head posed by the animation chain and
// drawn by the project's renderer, exactly as the plugin does it: the package's head and
// weights into faceover::puppet::Deformer, each chain frame through
// puppet::pose_from_frame and Deformer::deform (expression, jaw, lids, eyes and the
// head rotation of FAPs 48–50 about the top of the spine), then faceover::render
// through faceover::model::AvatarView (EGL, headless), on a thread of its own so the
// window never waits for a frame.
//
// set_avatar() hands over a package (its head is copied once; its weights are loaded or,
// for a package without them, computed on the preview's thread, about a second).
// set_face() hands over a chain frame; set_pose() is the operator's own turn on top of
// it (yaw/pitch/roll in radians, MPEG-4 signs: +yaw turns the head to the face's left),
// which dragging with the mouse changes (pose_changed() tells). Requests are
// coalesced: the render thread draws only the newest, and the widget shows the last
// finished frame. Colours: the texture's working space to the OCIO config's default
// display and view.
//
// Threading: the widget is the GUI thread's; deformation and rendering (EGL context,
// GL calls) happen only on the preview's own thread. Errors (no EGL, a head the
// deformer cannot use) are shown in the widget and reported by error().
#pragma once

#include <QImage>
#include <QRectF>
#include <QWidget>

#include <memory>

#include "faceover/anim/fap_frame.h"
#include "faceover/model/package.h"

namespace faceover::studio {

class AvatarPreview : public QWidget {
  Q_OBJECT
 public:
  explicit AvatarPreview(QWidget* parent = nullptr, int render_px = 360);
  ~AvatarPreview() override;

  /// The avatar to show, in its neutral face until the first set_face().
  void set_avatar(const faceover::model::AvatarPackage& package);
  /// One chain frame: the head is posed by its FAPs before the next render.
  void set_face(const faceover::anim::FapFrame& frame);
  /// The operator's turn, applied after the chain's pose.
  void set_pose(double yaw_rad, double pitch_rad, double roll_rad = 0);
  [[nodiscard]] bool has_head() const;
  /// Frames finished so far (tests wait on it).
  [[nodiscard]] int frames_rendered() const { return frames_; }
  [[nodiscard]] QImage last_frame() const { return frame_; }
  /// The source_sequence of the chain frame behind last_frame() (0: the neutral face).
  [[nodiscard]] uint64_t rendered_sequence() const { return rendered_sequence_; }
  /// Where the posed mouth is in last_frame()'s pixels: the box round the outer lip
  /// FDPs (8.1–8.4) and the chin (2.1), and the gap between the inner lip midpoints
  /// (2.2, 2.3) along the image's vertical.
  [[nodiscard]] QRectF mouth_rect_px() const { return mouth_rect_; }
  [[nodiscard]] double lip_gap_px() const { return lip_gap_px_; }
  [[nodiscard]] double yaw_rad() const { return yaw_; }

  QSize sizeHint() const override { return {360, 360}; }

 signals:
  void pose_changed(double yaw_rad, double pitch_rad);
  void error(const QString& message);
  void frame_ready();

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;

 private:
  void request_frame();
  struct Worker;
  std::unique_ptr<Worker> worker_;
  QImage frame_;
  QString error_;
  int frames_ = 0;
  uint64_t rendered_sequence_ = 0;
  QRectF mouth_rect_;
  double lip_gap_px_ = 0;
  double yaw_ = 0, pitch_ = 0, roll_ = 0;
  QPointF drag_start_;
  double drag_yaw_ = 0, drag_pitch_ = 0;
};

}  // namespace faceover::studio
