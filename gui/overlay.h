#pragma once
// What is drawn over a rendered image, on screen and burned into an exported one: the patient
// directions on the image edges, an orientation cube, a scale bar (parallel projection), the
// patient and study, the classification's name and "RenderVox". One painter for both, so the
// report shows what the viewer showed.
#include <QPainter>
#include <QRect>
#include <QString>

#include "scene/camera.h"

namespace rvx::gui {

struct OverlayContent {
  bool orientation_labels = true;
  bool orientation_cube = true;
  bool scale_bar = true;         // drawn for parallel projection only
  QString patient;               // e.g. "DOE^JANE  ID 12345", or an anonymised label; empty: none
  QString study;                 // e.g. "Study 2021-03-04  CT head"
  QString classification;        // the table's name
  QString brand = "RenderVox";
  QString status;                // a transient line (window/level while dragging)
};

// Draws over `rect`, which shows `camera`'s image; `pixel_size_mm` is the size in mm of one of
// the rect's pixels at the scene centre (0: no scale bar).
void paint_overlay(QPainter& painter, const QRect& rect, const Camera& camera, double pixel_size_mm,
                   const OverlayContent& content);

class SceneModel;
// What the overlay says about the model's scene: the patient's name and ID and the study date
// from the DICOM source, or `anonymised` instead when it is not empty; the classification.
OverlayContent scene_annotation(const SceneModel& model, const QString& anonymised = QString());

// "Doe^Jane" -> "DOE, Jane"; DICOM dates YYYYMMDD -> YYYY-MM-DD.
QString display_person_name(const std::string& dicom_name);
QString display_date(const std::string& dicom_date);

}  // namespace rvx::gui
