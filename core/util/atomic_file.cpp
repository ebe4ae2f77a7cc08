// SPDX-License-Identifier: MIT
#include "util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "util/error.h"

namespace irt {
namespace fs = std::filesystem;

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
    const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw Error(target_.string() + ": cannot write: folder '" + dir.string() +
                    "' does not exist");
    std::random_device rd;
    std::string name = ".";  // appended piecewise: GCC 12 warns falsely on a chain of +
    name += target_.stem().string();
    name += ".tmp-";
    name += std::to_string(rd());
    name += target_.extension().string();
    temp_ = dir / name;
}

AtomicFile::~AtomicFile() {
    if (committed_)
        return;
    std::error_code ec;
    fs::remove(temp_, ec);
}

void AtomicFile::commit() {
    const int fd = ::open(temp_.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
        const std::string why = std::strerror(errno);
        if (fd >= 0)
            ::close(fd);
        throw Error(target_.string() + ": cannot write: " + why);
    }
    ::close(fd);
    std::error_code ec;
    fs::rename(temp_, target_, ec);
    if (ec)
        throw Error(target_.string() + ": cannot write: " + ec.message());
    committed_ = true;
}

void writeFileAtomic(const fs::path& target, std::string_view contents) {
    AtomicFile file(target);
    const int fd = ::open(file.tempPath().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0)
        throw Error(target.string() + ": cannot write: " + std::strerror(errno));
    size_t done = 0;
    while (done < contents.size()) {
        const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            const std::string why = std::strerror(errno);
            ::close(fd);
            throw Error(target.string() + ": cannot write: " + why);
        }
        done += size_t(n);
    }
    if (::close(fd) != 0)
        throw Error(target.string() + ": cannot write: " + std::strerror(errno));
    file.commit();
}

}  // namespace irt
