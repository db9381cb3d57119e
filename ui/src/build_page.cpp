#include "faceover/studio/build_page.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QMetaObject>
#include <QPlainTextEdit>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>


#include <filesystem>

#include "faceover/model/build.h"
#include "faceover/model/markup.h"
#include "faceover/model/package.h"
#include "faceover/studio/avatar_preview.h"

namespace faceover::studio {

int BuildPage::percent_for_stage(const QString& line) {
  // The stages faceover::model::build_avatar_package reports, in order, with the share
  // of the time each one ends at (measured on the generic head: the generic head, the
  // conformance and the texture dominate).
  static const std::pair<const char*, int> kStages[] = {{"mark-up:", 3},   {"photos:", 8},      {"generic head:", 10},
                                                        {"feature points:", 40}, {"conformed:", 60}, {"texture:", 92},
                                                        {"package:", 100}};
  for (const auto& [prefix, pct] : kStages)
    if (line.startsWith(prefix)) return pct;
  return 0;
}

BuildPage::BuildPage(QWidget* parent) : QWidget(parent) {
  markup_ = new QLineEdit(this);
  markup_->setPlaceholderText("save the mark-up first (screen 1), or choose one");
  name_ = new QLineEdit("avatar", this);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, 100);
  bar_->setValue(0);
  build_ = new QPushButton("Build avatar", this);
  cancel_ = new QPushButton("Cancel", this);
  cancel_->setEnabled(false);
  save_ = new QPushButton("Save package…", this);
  save_->setEnabled(false);
  auto* browse = new QPushButton("…", this);
  log_ = new QPlainTextEdit(this);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(200);
  preview_ = new AvatarPreview(this);

  auto* form = new QFormLayout;
  auto* row = new QHBoxLayout;
  row->addWidget(markup_, 1);
  row->addWidget(browse);
  form->addRow("Mark-up", row);
  form->addRow("Avatar name", name_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(build_);
  buttons->addWidget(cancel_);
  buttons->addWidget(save_);
  buttons->addStretch();
  auto* left = new QVBoxLayout;
  left->addLayout(form);
  left->addLayout(buttons);
  left->addWidget(bar_);
  left->addWidget(new QLabel("Pipeline", this));
  left->addWidget(log_, 1);
  auto* main = new QHBoxLayout;
  main->addLayout(left, 1);
  main->addWidget(preview_, 1);
  auto* top = new QVBoxLayout(this);
  top->addLayout(main, 1);
  top->addWidget(line_.label());

  connect(browse, &QPushButton::clicked, this, [this] {
    if (auto p = QFileDialog::getOpenFileName(this, "Mark-up", {}, "Mark-up (*.json)"); !p.isEmpty()) set_markup_file(p);
  });
  connect(build_, &QPushButton::clicked, this, [this] { start_build(); });
  connect(cancel_, &QPushButton::clicked, this, [this] { cancel_build(); });
  connect(save_, &QPushButton::clicked, this, [this] {
    if (auto d = QFileDialog::getExistingDirectory(this, "Save the avatar package into"); !d.isEmpty()) save_package(d);
  });
  connect(preview_, &AvatarPreview::error, this, [this](const QString& m) { tell(m, true); });
}

BuildPage::~BuildPage() {
  if (cancel_flag_) *cancel_flag_ = true;
  join();
}

void BuildPage::join() {
  if (thread_.joinable()) thread_.join();
}

void BuildPage::set_markup_file(const QString& path) { markup_->setText(path); }
QString BuildPage::markup_file() const { return markup_->text(); }
int BuildPage::progress_percent() const { return bar_->value(); }

void BuildPage::tell(const QString& message, bool error) {
  line_.tell(message, error);
  emit status(message);
}

bool BuildPage::start_build() {
  if (running_) {
    tell("a build is already running", true);
    return false;
  }
  const QString markup = markup_->text();
  if (markup.isEmpty()) {
    tell("no mark-up: save one on the mark-up screen first", true);
    return false;
  }
  // Photo paths: the files the mark-up names, beside it. Read here (fast) so a missing
  // photo is reported before a thread starts.
  faceover::model::BuildFiles files;
  try {
    const auto m = faceover::model::load_markup(markup.toStdString());
    const QDir dir = QFileInfo(markup).absoluteDir();
    files.front = dir.absoluteFilePath(QString::fromStdString(m.front.image)).toStdString();
    files.side = dir.absoluteFilePath(QString::fromStdString(m.side.image)).toStdString();
  } catch (const std::exception& e) {
    tell(QString("cannot build: %1").arg(e.what()), true);
    return false;
  }
  join();
  staging_ = std::make_unique<QTemporaryDir>();
  if (!staging_->isValid()) {
    tell("cannot create a staging folder: " + staging_->errorString(), true);
    return false;
  }
  files.markup = markup.toStdString();
  files.out_dir = staging_->path().toStdString();
  files.name = name_->text().isEmpty() ? "avatar" : name_->text().toStdString();
  cancel_flag_ = std::make_shared<std::atomic<bool>>(false);
  running_ = true;
  has_result_ = false;
  bar_->setValue(0);
  log_->clear();
  build_->setEnabled(false);
  save_->setEnabled(false);
  cancel_->setEnabled(true);
  tell("building from " + markup, false);
  QPointer<BuildPage> self(this);
  auto flag = cancel_flag_;
  thread_ = std::thread([self, flag, files] {
    bool ok = false, cancelled = false;
    QString message;
    try {
      // The long stages poll the flag inside (model/cancel.h), so a cancel stops the
      // build within a render or a few thousand vertices, not at the stage's end.
      faceover::model::BuildOptions options;
      options.cancel = [flag] { return flag->load(); };
      faceover::model::build_avatar_package(files, options, [&](const std::string& line) {
        const QString l = QString::fromStdString(line);
        QMetaObject::invokeMethod(self, [self, l] { if (self) self->on_progress(l); }, Qt::QueuedConnection);
      });
      ok = !*flag;
      cancelled = *flag;
    } catch (const faceover::model::BuildCancelled&) {
      cancelled = true;
    } catch (const std::exception& e) {
      message = e.what();
    }
    QMetaObject::invokeMethod(self, [self, ok, cancelled, message] { if (self) self->on_done(ok, cancelled, message); },
                              Qt::QueuedConnection);
  });
  return true;
}

void BuildPage::cancel_build() {
  if (!running_ || !cancel_flag_) return;
  *cancel_flag_ = true;
  cancel_->setEnabled(false);
  tell("cancelling…", false);
}

void BuildPage::on_progress(const QString& line) {
  log_->appendPlainText(line);
  emit progress_line(line);
  if (const int pct = percent_for_stage(line); pct > bar_->value()) bar_->setValue(pct);
}

void BuildPage::on_done(bool ok, bool cancelled, const QString& message) {
  join();
  running_ = false;
  build_->setEnabled(true);
  cancel_->setEnabled(false);
  if (cancelled) {
    staging_.reset();
    bar_->setValue(0);
    tell("build cancelled; nothing was written", false);
    emit build_finished(false);
    return;
  }
  if (!ok) {
    staging_.reset();
    tell("build failed: " + message, true);
    emit build_finished(false);
    return;
  }
  try {
    const auto pkg = faceover::model::load_package(staging_->path().toStdString());
    preview_->set_avatar(pkg);
  } catch (const std::exception& e) {
    tell(QString("the built package does not load: %1").arg(e.what()), true);
    emit build_finished(false);
    return;
  }
  has_result_ = true;
  save_->setEnabled(true);
  tell("avatar built; turn it with the mouse, then save the package", false);
  emit build_finished(true);
}

bool BuildPage::save_package(const QString& dir) {
  if (!has_result_ || !staging_) {
    tell("nothing to save: build an avatar first", true);
    return false;
  }
  namespace fs = std::filesystem;
  try {
    const fs::path src = staging_->path().toStdString(), dst = dir.toStdString();
    fs::create_directories(dst);
    // Every file but the manifest first: a folder with a manifest is a whole package.
    for (const auto& e : fs::directory_iterator(src))
      if (e.is_regular_file() && e.path().filename() != "manifest.json") {
        fs::copy_file(e.path(), dst / (e.path().filename().string() + ".part"), fs::copy_options::overwrite_existing);
        fs::rename(dst / (e.path().filename().string() + ".part"), dst / e.path().filename());
      }
    fs::copy_file(src / "manifest.json", dst / "manifest.json.part", fs::copy_options::overwrite_existing);
    fs::rename(dst / "manifest.json.part", dst / "manifest.json");
    (void)faceover::model::load_package(dst);  // check what was written
  } catch (const std::exception& e) {
    tell(QString("package not saved to %1: %2").arg(dir, e.what()), true);
    return false;
  }
  tell("package saved to " + dir, false);
  emit package_saved(dir);
  return true;
}

}  // namespace faceover::studio
