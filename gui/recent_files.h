#pragma once
// The files opened last (volumes, DICOM series, scenes, meshes, labels), kept in the user's
// settings and offered under File > Open Recent.
#include <QObject>
#include <QString>
#include <QStringList>

class QMenu;

namespace rvx::gui {

struct RecentEntry {
  QString kind;  // "volume", "dicom", "scene", "mesh", "labels"
  QString path;
  QString series;  // dicom: the stack id
  QString label() const;
};

class RecentFiles : public QObject {
  Q_OBJECT
 public:
  explicit RecentFiles(QObject* parent = nullptr);
  void add(const RecentEntry& entry);
  QList<RecentEntry> entries() const;
  // Fills `menu` with the entries (and Clear); triggered() carries the entry.
  void fill(QMenu* menu);

 Q_SIGNALS:
  void triggered(const rvx::gui::RecentEntry& entry);

 private:
  static constexpr int kKeep = 10;
};

}  // namespace rvx::gui
