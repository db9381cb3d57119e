// faceover/studio/markup_page.h — screen 1: the actor mark-up (paper §2.1). Front and
// side photo editors, the list of points still to mark, the example diagram, and the
// file actions (open photos, automatic guess, load/save the mark-up, undo/redo).
//
// Each action has a method taking its path (the buttons ask with a file dialog and call
// it), so tests drive the same code. Failures go to the page's message line and a
// non-modal dialog; last_message() is what the operator was told last.
//
// Threading: GUI thread only.
#pragma once

#include <QWidget>

#include "faceover/studio/markup_document.h"

class QLabel;
class QListWidget;

#include "faceover/studio/operator_line.h"

namespace faceover::studio {

class MarkupView;
class ExampleDiagram;

class MarkupPage : public QWidget {
  Q_OBJECT
 public:
  explicit MarkupPage(QWidget* parent = nullptr);

  MarkupDocument* document() { return &doc_; }
  MarkupView* view(Photo photo) { return photo == Photo::Front ? front_ : side_; }

  bool open_photo(Photo photo, const QString& path);
  bool auto_guess(Photo photo);
  bool load_markup(const QString& path);
  bool save_markup(const QString& path);
  void select_point(Photo photo, const std::string& fdp);

  [[nodiscard]] QString last_message() const { return line_.last_message(); }
  [[nodiscard]] bool last_was_error() const { return line_.last_was_error(); }

 signals:
  void status(const QString& message);
  /// A mark-up was saved to (or loaded from) this file: the build screen takes it.
  void markup_file_ready(const QString& path);

 private:
  void tell(const QString& message, bool error);
  void refresh_list();

  MarkupDocument doc_;
  MarkupView* front_ = nullptr;
  MarkupView* side_ = nullptr;
  ExampleDiagram* example_ = nullptr;
  QListWidget* list_ = nullptr;
  OperatorLine line_{this, "mark-up"};
};

}  // namespace faceover::studio
