#include "faceover/studio/operator_line.h"

#include <QLabel>
#include <QMessageBox>

#include <utility>

namespace faceover::studio {

OperatorLine::OperatorLine(QWidget* page, QString screen)
    : page_(page), screen_(std::move(screen)), label_(new QLabel(page)) {
  label_->setWordWrap(true);
}

void OperatorLine::tell(const QString& message, bool error) {
  last_message_ = message;
  last_was_error_ = error;
  label_->setText(message);
  label_->setStyleSheet(error ? "color: #b00020;" : "");
  if (!error) return;
  auto* box = new QMessageBox(QMessageBox::Warning, "faceover-studio: " + screen_, message, QMessageBox::Ok, page_);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();  // non-modal: the window stays usable
}

void OperatorLine::show(const QString& message) {
  last_message_ = message;
  label_->setText(message);
}

}  // namespace faceover::studio
