#include "gui/recent_files.h"

#include <QFileInfo>
#include <QMenu>
#include <QSettings>

namespace rvx::gui {

QString RecentEntry::label() const {
  const QString name = QFileInfo(path).fileName().isEmpty() ? path : QFileInfo(path).fileName();
  if (kind == "dicom") return QObject::tr("%1 (DICOM series %2)").arg(name, series.left(24));
  return QString("%1 (%2)").arg(name, kind);
}

RecentFiles::RecentFiles(QObject* parent) : QObject(parent) {}

QList<RecentEntry> RecentFiles::entries() const {
  QList<RecentEntry> out;
  QSettings settings;
  const QStringList raw = settings.value("recent/files").toStringList();
  for (const QString& r : raw) {
    const QStringList parts = r.split('\t');
    if (parts.size() >= 2) out.push_back({parts[0], parts[1], parts.size() > 2 ? parts[2] : QString()});
  }
  return out;
}

void RecentFiles::add(const RecentEntry& entry) {
  QStringList raw;
  raw << entry.kind + '\t' + entry.path + '\t' + entry.series;
  for (const RecentEntry& e : entries())
    if (!(e.path == entry.path && e.series == entry.series) && raw.size() < kKeep)
      raw << e.kind + '\t' + e.path + '\t' + e.series;
  QSettings settings;
  settings.setValue("recent/files", raw);
}

void RecentFiles::fill(QMenu* menu) {
  menu->clear();
  const auto list = entries();
  for (const RecentEntry& e : list) {
    QAction* a = menu->addAction(e.label());
    a->setToolTip(e.path);
    connect(a, &QAction::triggered, this, [this, e] { Q_EMIT triggered(e); });
  }
  if (list.isEmpty()) menu->addAction(tr("(none)"))->setEnabled(false);
  menu->addSeparator();
  connect(menu->addAction(tr("Clear")), &QAction::triggered, this, [] { QSettings().remove("recent/files"); });
}

}  // namespace rvx::gui
