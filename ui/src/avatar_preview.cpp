#include "faceover/studio/avatar_preview.h"

#include <QMetaObject>
#include <QMouseEvent>
#include <QPainter>
#include <QPointer>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>

#include "faceover/colour/colour.h"
#include "faceover/model/view.h"
#include "faceover/puppet/deformer.h"
#include "faceover/puppet/pose.h"
#include "faceover/render/renderer.h"
#include "images.h"

namespace faceover::studio {

struct AvatarPreview::Worker {
  struct Turn {
    double yaw = 0, pitch = 0, roll = 0;
  };
  // Shared with the GUI thread (under mutex).
  std::mutex mutex;
  std::condition_variable cv;
  bool stop = false;
  std::optional<faceover::model::AvatarPackage> new_package;
  std::optional<faceover::anim::FapFrame> new_face;
  std::optional<Turn> turn;  // set = a frame is wanted
  bool has_head = false;
  std::thread thread;
  int px;

  explicit Worker(AvatarPreview* owner, int render_px) : px(render_px) {
    QPointer<AvatarPreview> target(owner);
    thread = std::thread([this, target] { run(target); });
  }
  ~Worker() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    cv.notify_all();
    thread.join();
  }

  void run(QPointer<AvatarPreview> target) {
    std::unique_ptr<faceover::render::Renderer> renderer;
    std::unique_ptr<faceover::puppet::Deformer> deformer;
    std::unique_ptr<faceover::model::AvatarView> view;
    std::optional<faceover::colour::Processor> to_display;
    uint64_t sequence = 0;
    auto post_error = [&](const std::string& what) {
      QMetaObject::invokeMethod(target, [target, what] {
        if (!target) return;
        target->error_ = QString::fromStdString(what);
        target->update();
        emit target->error(target->error_);
      }, Qt::QueuedConnection);
    };
    for (;;) {
      Turn req;
      std::optional<faceover::model::AvatarPackage> package;
      std::optional<faceover::anim::FapFrame> face;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait(lock, [&] { return stop || turn || new_package; });
        if (stop) return;
        package.swap(new_package);
        face.swap(new_face);
        if (!turn) continue;
        req = *turn;
        turn.reset();
      }
      try {
        if (package) {
          view.reset();
          deformer.reset();
          sequence = 0;
          // The plugin's own set-up (plugin/src/avatar_layer.cpp): the package's weights
          // with the default method, the deformer over its head, a view over posed().
          auto weights = faceover::puppet::package_weights(*package);
          deformer = std::make_unique<faceover::puppet::Deformer>(package->head, std::move(weights));
          if (!renderer) renderer = std::make_unique<faceover::render::Renderer>(px, px, 2);
          view = std::make_unique<faceover::model::AvatarView>(*renderer, deformer->posed());
          const auto cfg = faceover::colour::ColourConfig::resolve();
          const std::string display = cfg.default_display();
          to_display = cfg.display_view(package->info.texture_colour_space, display, cfg.default_view(display));
        }
        if (!view || !deformer) continue;
        if (face) {
          deformer->deform(faceover::puppet::pose_from_frame(*face, deformer->fapu()));
          sequence = face->source_sequence;
        }
        const faceover::model::Head& head = deformer->posed();
        const faceover::model::Head& neutral = deformer->neutral();
        // Framed on the neutral head, so the camera holds still while the face moves.
        const glm::vec3 target_pt(0.0f, 0.5f * (neutral.y_min + neutral.y_max) + 0.03f, 0.0f);
        const float height = (neutral.y_max - neutral.y_min) * 1.08f;
        const auto cam = faceover::render::Camera::perspective(target_pt + glm::vec3(0, 0.08f, 1), target_pt, {0, 1, 0},
                                                                2 * std::atan(height / 2), 1.0f, 0.1f, 5.0f);
        // The operator's turn, MPEG-4 signs: +yaw to the face's left (about +y), +pitch
        // nods down (about +x with y up, z forward), +roll to the face's right (about -z).
        glm::mat4 m(1.0f);
        m = glm::rotate(m, static_cast<float>(req.yaw), glm::vec3(0, 1, 0));
        m = glm::rotate(m, static_cast<float>(req.pitch), glm::vec3(1, 0, 0));
        m = glm::rotate(m, static_cast<float>(req.roll), glm::vec3(0, 0, -1));
        const auto light = faceover::render::Lighting::single(glm::vec3(0.4f, 0.6f, 1.0f), 0.35f);
        const faceover::ImageRGBA img = view->render(cam, m, light);
        QImage q = render_to_qimage(img, *to_display, QColor(46, 46, 52));
        // The posed mouth in the picture's pixels (GL: y up, so flip).
        const glm::mat4 clip_from_head = cam.projection * cam.view * m;
        auto project = [&](const char* fdp) {
          const glm::vec4 c = clip_from_head * glm::vec4(head.fdps.at(fdp).position, 1.0f);
          return QPointF((c.x / c.w * 0.5 + 0.5) * px, (0.5 - c.y / c.w * 0.5) * px);
        };
        QPointF lo = project("2.1"), hi = lo;
        for (const char* f : {"8.1", "8.2", "8.3", "8.4"}) {
          const QPointF q = project(f);
          lo = QPointF(std::min(lo.x(), q.x()), std::min(lo.y(), q.y()));
          hi = QPointF(std::max(hi.x(), q.x()), std::max(hi.y(), q.y()));
        }
        const QRectF mouth(lo, hi);
        const double gap = project("2.3").y() - project("2.2").y();
        QMetaObject::invokeMethod(target, [target, q, sequence, mouth, gap] {
          if (!target) return;
          target->frame_ = q;
          target->rendered_sequence_ = sequence;
          target->mouth_rect_ = mouth;
          target->lip_gap_px_ = gap;
          target->error_.clear();
          ++target->frames_;
          target->update();
          emit target->frame_ready();
        }, Qt::QueuedConnection);
      } catch (const std::exception& e) {
        post_error(std::string("avatar preview: ") + e.what());
      }
    }
  }
};

AvatarPreview::AvatarPreview(QWidget* parent, int render_px)
    : QWidget(parent), worker_(std::make_unique<Worker>(this, render_px)) {
  setMinimumSize(200, 200);
}

AvatarPreview::~AvatarPreview() { worker_.reset(); }

void AvatarPreview::request_frame() {
  {
    std::lock_guard<std::mutex> lock(worker_->mutex);
    if (!worker_->has_head) return;
    worker_->turn = Worker::Turn{yaw_, pitch_, roll_};
  }
  worker_->cv.notify_all();
}

void AvatarPreview::set_avatar(const faceover::model::AvatarPackage& package) {
  {
    std::lock_guard<std::mutex> lock(worker_->mutex);
    worker_->new_package = package;
    worker_->new_face.reset();
    worker_->has_head = true;
  }
  request_frame();
}

bool AvatarPreview::has_head() const {
  std::lock_guard<std::mutex> lock(worker_->mutex);
  return worker_->has_head;
}

void AvatarPreview::set_face(const faceover::anim::FapFrame& frame) {
  {
    std::lock_guard<std::mutex> lock(worker_->mutex);
    if (!worker_->has_head) return;
    worker_->new_face = frame;
  }
  request_frame();
}

void AvatarPreview::set_pose(double yaw_rad, double pitch_rad, double roll_rad) {
  yaw_ = yaw_rad;
  pitch_ = pitch_rad;
  roll_ = roll_rad;
  request_frame();
}

void AvatarPreview::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(46, 46, 52));
  if (!frame_.isNull()) {
    const double s = std::min(width() / double(frame_.width()), height() / double(frame_.height()));
    const QSizeF sz(frame_.width() * s, frame_.height() * s);
    p.setRenderHint(QPainter::SmoothPixmapTransform);
    p.drawImage(QRectF(QPointF((width() - sz.width()) / 2, (height() - sz.height()) / 2), sz), frame_);
  }
  p.setPen(error_.isEmpty() ? QColor(200, 200, 200) : QColor(255, 110, 110));
  const QString text = !error_.isEmpty() ? error_
                       : frame_.isNull() ? QString("no avatar yet")
                                         : QString("turn: yaw %1°  pitch %2°  (drag to turn)")
                                               .arg(yaw_ * 180 / M_PI, 0, 'f', 0)
                                               .arg(pitch_ * 180 / M_PI, 0, 'f', 0);
  p.drawText(rect().adjusted(6, 6, -6, -6), Qt::AlignBottom | Qt::AlignLeft | Qt::TextWordWrap, text);
}

void AvatarPreview::mousePressEvent(QMouseEvent* e) {
  drag_start_ = e->position();
  drag_yaw_ = yaw_;
  drag_pitch_ = pitch_;
}

void AvatarPreview::mouseMoveEvent(QMouseEvent* e) {
  const QPointF d = e->position() - drag_start_;
  const double yaw = drag_yaw_ + d.x() * 0.01;
  const double pitch = std::clamp(drag_pitch_ + d.y() * 0.01, -1.2, 1.2);
  set_pose(yaw, pitch, roll_);
  emit pose_changed(yaw, pitch);
}

}  // namespace faceover::studio
