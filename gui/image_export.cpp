#include "gui/image_export.h"

#include <QPainter>

#include <algorithm>
#include <cmath>

#include "gui/overlay.h"
#include "io/png.h"
#include "io/secondary_capture.h"

namespace rvx::gui {
namespace {

Rgb8Image to_rgb8(const QImage& image) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB888);
  Rgb8Image out{rgb.width(), rgb.height(), {}};
  out.rgb.resize(std::size_t(rgb.width()) * std::size_t(rgb.height()) * 3);
  for (int y = 0; y < rgb.height(); ++y)
    std::copy_n(rgb.constScanLine(y), std::size_t(rgb.width()) * 3, out.rgb.data() + std::size_t(y) * rgb.width() * 3);
  return out;
}

}  // namespace

QSize export_size(const Camera& viewport, int longest) {
  longest = std::clamp(longest, 16, 4096);
  const double aspect = double(std::max(1, viewport.width)) / double(std::max(1, viewport.height));
  if (aspect >= 1.0) return {longest, std::max(16, int(std::lround(longest / aspect)))};
  return {std::max(16, int(std::lround(longest * aspect))), longest};
}

ImageExporter::ImageExporter(SceneModel* model, RenderController* controller, QObject* parent)
    : QObject(parent), model_(model), controller_(controller) {
  connect(controller_, &RenderController::offscreenProgress, this, [this](quint64 id, double f) {
    if (id == id_) Q_EMIT progress(f);
  });
  connect(controller_, &RenderController::offscreenDone, this, &ImageExporter::done);
  connect(controller_, &RenderController::offscreenFailed, this, &ImageExporter::failed);
}

void ImageExporter::start(const ExportRequest& request) {
  request_ = request;
  request_.width = std::clamp(request_.width, 16, 4096);
  request_.height = std::clamp(request_.height, 16, 4096);
  Camera camera = model_->description().camera;
  camera.width = request_.width;
  camera.height = request_.height;
  image_ = QImage();
  id_ = controller_->request_offscreen(camera);
}

void ImageExporter::cancel() {
  if (id_) controller_->cancel_offscreen();
}

void ImageExporter::failed(quint64 id, const QString& message) {
  if (id != id_) return;
  id_ = 0;
  Q_EMIT finished(false, message);
}

void ImageExporter::done(quint64 id, std::shared_ptr<const rvx::Image> image, const FrameInfo& info) {
  if (id != id_) return;
  id_ = 0;
  Rgb8Image pixels{image->width, image->height, image->to_rgb8()};
  QImage q(pixels.rgb.data(), pixels.width, pixels.height, pixels.width * 3, QImage::Format_RGB888);
  image_ = q.copy();
  if (request_.annotate) {
    QPainter p(&image_);
    paint_overlay(p, image_.rect(), info.camera, info.pixel_size_mm, scene_annotation(*model_, request_.anonymised_label));
    p.end();
    pixels = to_rgb8(image_);
  }
  Status st = Ok{};
  if (request_.format == ExportRequest::Format::png) {
    st = write_png(request_.path, pixels);
  } else {
    SecondaryCaptureInfo sc = secondary_capture_info(model_->description(), nullptr);
    // The series joins the source study under the source's identifiers; an anonymised label only
    // changes what is drawn into the pixels.
    sc.source = model_->volume_info().patient_study;
    sc.burned_in_annotation =
        request_.annotate && request_.anonymised_label.isEmpty() && !scene_annotation(*model_).patient.isEmpty();
    st = write_secondary_capture(request_.path, pixels, sc);
  }
  if (!st) {
    Q_EMIT finished(false, QString::fromStdString(st.error()));
    return;
  }
  Q_EMIT finished(true, QString::fromStdString(request_.path));
}

}  // namespace rvx::gui
