// faceover/studio/build_page.h — screen 2: the avatar build (paper §2.2–2.3). Runs
// faceover::model::build_avatar_package from the saved mark-up and its photos on a
// worker thread, with a progress bar driven by the pipeline's stage lines and a Cancel
// that the long stages poll inside (model/cancel.h: the RBF conformance every few
// thousand vertices, the pelted texture between renders); the result is built into a private staging folder,
// shown as a rotatable render (AvatarPreview) and written where the operator chooses
// by save_package() (files copied, manifest last, so a folder with a manifest is whole).
//
// Threading: the build runs on its own std::thread; results come back as queued calls.
// Errors: the page's message line and a non-modal dialog, naming the file at fault.
#pragma once

#include <QTemporaryDir>
#include <QWidget>

#include <atomic>
#include <memory>
#include <thread>

class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QPlainTextEdit;

#include "faceover/studio/operator_line.h"

namespace faceover::studio {

class AvatarPreview;

class BuildPage : public QWidget {
  Q_OBJECT
 public:
  explicit BuildPage(QWidget* parent = nullptr);
  ~BuildPage() override;

  /// The mark-up to build from; its photos are the files it names beside it.
  void set_markup_file(const QString& path);
  [[nodiscard]] QString markup_file() const;
  /// Starts a build (false, with the reason, if one is running or there is no mark-up).
  bool start_build();
  void cancel_build();
  [[nodiscard]] bool building() const { return running_; }
  /// Copies the last built package into `dir` (created if needed).
  bool save_package(const QString& dir);
  [[nodiscard]] int progress_percent() const;
  [[nodiscard]] bool has_result() const { return has_result_; }
  [[nodiscard]] QString last_message() const { return line_.last_message(); }
  [[nodiscard]] bool last_was_error() const { return line_.last_was_error(); }
  AvatarPreview* preview() { return preview_; }

  /// The percentage reached once the pipeline has printed `line` (0 if unknown).
  static int percent_for_stage(const QString& line);

 signals:
  void status(const QString& message);
  /// One line of the pipeline's progress, as it arrives (the log shows them).
  void progress_line(const QString& line);
  /// Started, finished (ok / not) or cancelled.
  void build_finished(bool ok);
  /// A package was saved (the monitor can preview it).
  void package_saved(const QString& dir);

 private:
  void tell(const QString& message, bool error);
  void on_progress(const QString& line);
  void on_done(bool ok, bool cancelled, const QString& message);
  void join();

  QLineEdit* markup_ = nullptr;
  QLineEdit* name_ = nullptr;
  QProgressBar* bar_ = nullptr;
  QPushButton* build_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QPushButton* save_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  AvatarPreview* preview_ = nullptr;
  std::unique_ptr<QTemporaryDir> staging_;
  std::thread thread_;
  std::shared_ptr<std::atomic<bool>> cancel_flag_;
  bool running_ = false;
  bool has_result_ = false;
  OperatorLine line_{this, "avatar build"};
};

}  // namespace faceover::studio
