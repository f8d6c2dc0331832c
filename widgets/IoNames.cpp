// SPDX-License-Identifier: Apache-2.0
#include "IoNames.hpp"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>

namespace wb::widgets {

bool loadIoNames(const QString& file, IoNames& names, QString& error) {
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly)) {
    error = QObject::tr("%1: cannot be read (%2)").arg(file, f.errorString());
    return false;
  }
  QJsonParseError pe;
  const QJsonDocument doc = QJsonDocument::fromJson(f.readAll(), &pe);
  if (doc.isNull()) {
    error = QObject::tr("%1: not valid JSON at byte %2 (%3)").arg(file).arg(pe.offset).arg(pe.errorString());
    return false;
  }
  if (!doc.isObject()) {
    error = QObject::tr("%1: expected an object with \"inputs\" and \"outputs\"").arg(file);
    return false;
  }
  IoNames out;
  out.source = file;
  for (const char* section : {"inputs", "outputs"}) {
    const QJsonValue v = doc.object().value(QLatin1String(section));
    if (v.isUndefined()) continue;
    if (!v.isObject()) {
      error = QObject::tr("%1: \"%2\" must be an object of bit number to name").arg(file, QLatin1String(section));
      return false;
    }
    const QJsonObject o = v.toObject();
    for (auto it = o.begin(); it != o.end(); ++it) {
      bool ok = false;
      const int bit = it.key().toInt(&ok);
      if (!ok || bit < 0 || bit > 65535) {
        error = QObject::tr("%1: %2.\"%3\": a bit number must be 0..65535").arg(file, QLatin1String(section), it.key());
        return false;
      }
      if (!it.value().isString()) {
        error = QObject::tr("%1: %2.\"%3\": the name must be a string").arg(file, QLatin1String(section), it.key());
        return false;
      }
      (section[0] == 'i' ? out.inputs : out.outputs).insert(bit, it.value().toString());
    }
  }
  names = out;
  return true;
}

}  // namespace wb::widgets
