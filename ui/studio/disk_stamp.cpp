// SPDX-License-Identifier: MIT
#include "studio/disk_stamp.h"

#include <QCryptographicHash>
#include <QFile>

namespace irt::studio {

DiskStamp DiskStamp::of(const QFileInfo& info, QByteArray hash) {
    return {true, info.size(), info.lastModified(), info.metadataChangeTime(), std::move(hash)};
}

bool DiskStamp::untouched(const QFileInfo& info) const {
    return exists && info.size() == size && info.lastModified() == modified &&
           info.metadataChangeTime() == changed;
}

std::optional<QByteArray> fileHash(const QString& path) {
    if (!QFileInfo(path).isFile())
        return std::nullopt;  // opening a FIFO would wait for a writer
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return std::nullopt;
    return QCryptographicHash::hash(file.readAll(), QCryptographicHash::Sha1);
}

}  // namespace irt::studio
