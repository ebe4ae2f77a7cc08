// SPDX-License-Identifier: MIT
#include "studio/disk_stamp.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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
    // Opened without waiting and checked on the descriptor: opening a FIFO to read would
    // wait for a writer, here on the GUI thread.
    const int fd = ::open(QFile::encodeName(path).constData(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return std::nullopt;
    struct stat st {};
    QFile file;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
        !file.open(fd, QIODevice::ReadOnly, QFileDevice::AutoCloseHandle)) {
        ::close(fd);
        return std::nullopt;
    }
    QCryptographicHash hash(QCryptographicHash::Sha1);
    if (!hash.addData(&file))
        return std::nullopt;
    return hash.result();
}

}  // namespace irt::studio
