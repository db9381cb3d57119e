// How every screen tells the operator something: one message line at the foot of the
// screen, its last text kept for the window's status line and the tests, and errors also
// shown as a dialog that does not block the window. Each screen owns one OperatorLine
// (GUI thread only) and emits its own status signal beside tell().
#pragma once

#include <QString>

class QLabel;
class QWidget;

namespace faceover::studio {

class OperatorLine {
 public:
  /// Creates the word-wrapped label as a child of `page` (the page lays it out);
  /// `screen` titles the error dialogs: "faceover-studio: <screen>".
  OperatorLine(QWidget* page, QString screen);

  [[nodiscard]] QLabel* label() const { return label_; }
  /// Shows `message`, red and also as a non-modal warning dialog when `error`.
  void tell(const QString& message, bool error);
  /// Shows `message` without changing the line's colour and without a dialog (for
  /// messages that may repeat every frame).
  void show(const QString& message);

  [[nodiscard]] const QString& last_message() const { return last_message_; }
  [[nodiscard]] bool last_was_error() const { return last_was_error_; }

 private:
  QWidget* page_;
  QString screen_;
  QLabel* label_;
  QString last_message_;
  bool last_was_error_ = false;
};

}  // namespace faceover::studio
