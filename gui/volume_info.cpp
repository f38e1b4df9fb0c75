#include "gui/volume_info.h"

#include <algorithm>

namespace rvx::gui {

VolumeInfo measure_volume(const Volume& volume, bool demo, bool from_file) {
  VolumeInfo info;
  info.present = true;
  info.geometry = volume.geometry;
  info.modality = volume.modality;
  info.datatype = volume.datatype_name();
  std::tie(info.lo, info.hi) = volume.value_range();
  info.histogram = volume_histogram(volume, 256);
  info.defaults = classification_defaults(&volume, demo, from_file);
  info.patient_study = volume.patient_study;
  return info;
}

LabelsInfo measure_labels(const LabelVolume& labels) {
  LabelsInfo info;
  info.present = true;
  info.values = labels.values_present();
  info.values.erase(std::remove(info.values.begin(), info.values.end(), Label(0)), info.values.end());
  return info;
}

}  // namespace rvx::gui
