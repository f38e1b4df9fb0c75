#pragma once
// Export for reports: the scene rendered offscreen at a chosen size (not a window grab), with the
// annotation burned in when asked, saved as PNG or as a DICOM Secondary Capture in the source's
// study. Progress and cancellation come from the render controller.
#include <QImage>
#include <QObject>
#include <QString>

#include <memory>

#include "gui/render_controller.h"
#include "gui/scene_model.h"

namespace rvx::gui {

struct ExportRequest {
  enum class Format { png, dicom };
  std::string path;
  Format format = Format::png;
  int width = 1024, height = 1024;  // up to 4096 per side
  bool annotate = true;             // orientation, scale bar, patient, classification, "RenderVox"
  QString anonymised_label;         // drawn instead of the patient's name and ID
};

// The export size for a longest side of `longest` pixels, in the viewport's aspect.
QSize export_size(const Camera& viewport, int longest);

class ImageExporter : public QObject {
  Q_OBJECT
 public:
  ImageExporter(SceneModel* model, RenderController* controller, QObject* parent = nullptr);
  // Starts the render; finished() follows (after progress()).
  void start(const ExportRequest& request);
  void cancel();
  bool busy() const { return id_ != 0; }
  // The picture as saved (annotation included), after a successful export.
  const QImage& image() const { return image_; }

 Q_SIGNALS:
  void progress(double fraction);
  void finished(bool ok, const QString& message);

 private:
  void done(quint64 id, std::shared_ptr<const rvx::Image> image, const FrameInfo& info);
  void failed(quint64 id, const QString& message);

  SceneModel* model_;
  RenderController* controller_;
  ExportRequest request_;
  quint64 id_ = 0;
  QImage image_;
};

}  // namespace rvx::gui
