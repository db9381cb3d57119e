#include "faceover/studio/markup_page.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QSplitter>
#include <QVBoxLayout>


#include "faceover/studio/markup_view.h"

namespace faceover::studio {

MarkupPage::MarkupPage(QWidget* parent) : QWidget(parent) {
  front_ = new MarkupView(&doc_, Photo::Front, this);
  side_ = new MarkupView(&doc_, Photo::Side, this);
  example_ = new ExampleDiagram(this);
  list_ = new QListWidget(this);

  auto* buttons = new QHBoxLayout;
  auto button = [&](const QString& text, auto fn) {
    auto* b = new QPushButton(text, this);
    connect(b, &QPushButton::clicked, this, fn);
    buttons->addWidget(b);
    return b;
  };
  const QString images = "Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp);;All files (*)";
  button("Open front photo…", [this, images] {
    if (auto p = QFileDialog::getOpenFileName(this, "Front photo", {}, images); !p.isEmpty()) open_photo(Photo::Front, p);
  });
  button("Open side photo…", [this, images] {
    if (auto p = QFileDialog::getOpenFileName(this, "Side photo (the face's right side)", {}, images); !p.isEmpty())
      open_photo(Photo::Side, p);
  });
  button("Guess front", [this] { auto_guess(Photo::Front); });
  button("Guess side", [this] { auto_guess(Photo::Side); });
  button("Load mark-up…", [this] {
    if (auto p = QFileDialog::getOpenFileName(this, "Mark-up", {}, "Mark-up (*.json)"); !p.isEmpty()) load_markup(p);
  });
  button("Save mark-up…", [this] {
    if (auto p = QFileDialog::getSaveFileName(this, "Mark-up", doc_.file_path(), "Mark-up (*.json)"); !p.isEmpty())
      save_markup(p);
  });
  auto* undo = button("Undo", [this] { doc_.undo_stack()->undo(); });
  auto* redo = button("Redo", [this] { doc_.undo_stack()->redo(); });
  undo->setShortcut(QKeySequence::Undo);
  redo->setShortcut(QKeySequence::Redo);
  connect(doc_.undo_stack(), &QUndoStack::canUndoChanged, undo, &QWidget::setEnabled);
  connect(doc_.undo_stack(), &QUndoStack::canRedoChanged, redo, &QWidget::setEnabled);
  undo->setEnabled(false);
  redo->setEnabled(false);
  button("Fit", [this] {
    front_->fit_to_window();
    side_->fit_to_window();
  });
  buttons->addStretch();

  auto* right = new QVBoxLayout;
  right->addWidget(new QLabel("Points to mark (✓ placed):", this));
  right->addWidget(list_, 1);
  right->addWidget(example_);
  auto* views = new QHBoxLayout;
  views->addWidget(front_, 1);
  views->addWidget(side_, 1);
  views->addLayout(right);
  auto* top = new QVBoxLayout(this);
  top->addLayout(buttons);
  top->addLayout(views, 1);
  top->addWidget(line_.label());

  connect(&doc_, &MarkupDocument::changed, this, &MarkupPage::refresh_list);
  connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row < 0) return;
    const auto* item = list_->item(row);
    const Photo photo = static_cast<Photo>(item->data(Qt::UserRole + 1).toUInt());
    const std::string id = item->data(Qt::UserRole).toString().toStdString();
    (photo == Photo::Front ? front_ : side_)->select(id);
    (photo == Photo::Front ? side_ : front_)->select("");
    example_->show_point(photo, id);
  });
  for (MarkupView* v : {front_, side_}) {
    connect(v, &MarkupView::status, this, [this](const QString& m) { tell(m, false); });
    connect(v, &MarkupView::point_selected, this, [this, v](const QString& id) { example_->show_point(v->photo(), id.toStdString()); });
  }
  refresh_list();
}

void MarkupPage::refresh_list() {
  const int row = list_->currentRow();
  list_->blockSignals(true);
  list_->clear();
  for (Photo photo : {Photo::Front, Photo::Side})
    for (const auto& id : MarkupDocument::marked_fdps(photo)) {
      const bool placed = doc_.has_point(photo, id);
      auto* item = new QListWidgetItem(QString("%1 %2: %3").arg(placed ? "✓" : "·", photo == Photo::Front ? "front" : "side",
                                                               MarkupDocument::describe(id)),
                                       list_);
      item->setData(Qt::UserRole, QString::fromStdString(id));
      item->setData(Qt::UserRole + 1, static_cast<uint>(photo));
      if (!placed) item->setForeground(QColor(170, 40, 40));
    }
  list_->setCurrentRow(row);
  list_->blockSignals(false);
}

void MarkupPage::tell(const QString& message, bool error) {
  line_.tell(message, error);
  emit status(message);
}

bool MarkupPage::open_photo(Photo photo, const QString& path) {
  QString error;
  if (!doc_.load_photo(photo, path, &error)) {
    tell(error, true);
    return false;
  }
  view(photo)->fit_to_window();
  tell(QString("%1 photo: %2 (%3x%4)")
           .arg(photo == Photo::Front ? "front" : "side", path)
           .arg(doc_.image(photo).width())
           .arg(doc_.image(photo).height()),
       false);
  return true;
}

bool MarkupPage::auto_guess(Photo photo) {
  QString error;
  if (!doc_.auto_guess(photo, &error)) {
    tell(error, true);
    return false;
  }
  tell(photo == Photo::Front ? "front: points guessed from the tracker's eyes; drag the groups onto the face"
                             : "side: the generic profile placed; drag and scale the groups onto the face",
       false);
  return true;
}

bool MarkupPage::load_markup(const QString& path) {
  QString error;
  if (!doc_.load(path, &error)) {
    tell(error + " (nothing was changed)", true);
    return false;
  }
  front_->fit_to_window();
  side_->fit_to_window();
  tell("loaded " + path, false);
  emit markup_file_ready(doc_.file_path());
  return true;
}

bool MarkupPage::save_markup(const QString& path) {
  QString error;
  if (!doc_.save(path, &error)) {
    tell(error, true);
    return false;
  }
  tell("saved " + path, false);
  emit markup_file_ready(doc_.file_path());
  return true;
}

void MarkupPage::select_point(Photo photo, const std::string& fdp) {
  for (int i = 0; i < list_->count(); ++i) {
    const auto* item = list_->item(i);
    if (item->data(Qt::UserRole).toString().toStdString() == fdp &&
        static_cast<Photo>(item->data(Qt::UserRole + 1).toUInt()) == photo) {
      list_->setCurrentRow(i);
      return;
    }
  }
}

}  // namespace faceover::studio
