#pragma once
// Colour-bar legend of the current scale: one box per step with its edge values in mm.

#include <QWidget>

#include "reports/colour_scale.h"

namespace cadinspect {

class LegendWidget : public QWidget {
 public:
  explicit LegendWidget(QWidget* parent = nullptr);
  void SetScale(const ColourScale& scale, const QString& note);

 protected:
  void paintEvent(QPaintEvent* event) override;
  QSize sizeHint() const override;

 private:
  ColourScale scale_;
  QString note_;
};

}  // namespace cadinspect
