#include "gui/face_history.h"

#include <QDialog>
#include <QImage>
#include <QLabel>
#include <QMessageBox>
#include <QPixmap>
#include <QVBoxLayout>

#include "history/history_store.h"
#include "history/spc.h"
#include "history/spc_charts.h"

namespace cadinspect {

void ShowFaceHistory(QWidget* parent, const std::string& location, int face_id) {
  auto fail = [&](const std::string& why) {
    QMessageBox::information(parent, "Face history", QString::fromStdString(why));
  };
  std::unique_ptr<HistoryStore> store;
  if (Status s = HistoryStore::Open(location, {}, &store); !s.ok()) return fail(s.message());
  std::vector<SeriesPoint> points;
  if (Status s = store->FaceSeries(face_id, "mean_mm", 0, &points); !s.ok()) return fail(s.message());
  std::vector<double> values;
  for (const SeriesPoint& p : points) values.push_back(p.value);
  const SpcSummary summary =
      RunSpc(SpcOptions(), values, points.empty() ? SpcSummary::kNaN : points.back().lower_mm,
             points.empty() ? SpcSummary::kNaN : points.back().upper_mm);
  if (!summary.ok()) {
    return fail("Face " + std::to_string(face_id) + " in " + store->location() + ": " + summary.BriefReport());
  }
  SpcChartInfo info{"face:" + std::to_string(face_id) + " mean_mm", "mm", store->location()};
  const RgbImage chart = RenderIndividualsChart(summary, points, info, 1000, 620);
  // The image owns its pixels until the pixmap has copied them.
  const QImage image(chart.pixels.data(), chart.width, chart.height, 3 * chart.width, QImage::Format_RGB888);
  auto* dialog = new QDialog(parent);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->setWindowTitle(QString::fromStdString("Face " + std::to_string(face_id) + " over " +
                                                std::to_string(points.size()) + " parts"));
  auto* layout = new QVBoxLayout(dialog);
  auto* picture = new QLabel(dialog);
  picture->setPixmap(QPixmap::fromImage(image.copy()));
  layout->addWidget(picture);
  auto* text = new QLabel(QString::fromStdString(summary.FullReport()), dialog);
  text->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(text);
  dialog->show();
}

}  // namespace cadinspect
