#include "gui/legend_widget.h"

#include <QPainter>
#include <cmath>

#include "common/number_format.h"

namespace cadinspect {

LegendWidget::LegendWidget(QWidget* parent) : QWidget(parent) { setMinimumHeight(120); }

void LegendWidget::SetScale(const ColourScale& scale, const QString& note) {
  scale_ = scale;
  note_ = note;
  setMinimumHeight(sizeHint().height());
  updateGeometry();
  update();
}

QSize LegendWidget::sizeHint() const {
  return {220, 26 + 18 * static_cast<int>(scale_.steps().size()) + 18};
}

void LegendWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::TextAntialiasing);
  const int box_w = 28, row_h = 18;
  painter.drawText(4, 14, QString("Deviation (mm)  ") + note_);
  // Most positive step on top, like a thermometer.
  const auto& steps = scale_.steps();
  int y = 22;
  for (auto it = steps.rbegin(); it != steps.rend(); ++it, y += row_h) {
    painter.fillRect(4, y, box_w, row_h - 2, QColor(it->colour.r, it->colour.g, it->colour.b));
    QString range;
    if (std::isinf(it->lower_mm)) {
      range = QString("< %1").arg(QString::fromStdString(FormatSignedMm(it->upper_mm)));
    } else if (std::isinf(it->upper_mm)) {
      range = QString("> %1").arg(QString::fromStdString(FormatSignedMm(it->lower_mm)));
    } else {
      range = QString("%1 .. %2").arg(QString::fromStdString(FormatSignedMm(it->lower_mm)),
                                      QString::fromStdString(FormatSignedMm(it->upper_mm)));
    }
    painter.drawText(box_w + 10, y + row_h - 5, range + "  " + QString::fromStdString(it->role));
  }
  const Rgb g = scale_.no_data_colour();
  painter.fillRect(4, y, box_w, row_h - 2, QColor(g.r, g.g, g.b));
  painter.drawText(box_w + 10, y + row_h - 5, "no deviation (outlier / unlabelled)");
}

}  // namespace cadinspect
