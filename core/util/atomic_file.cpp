// SPDX-License-Identifier: MIT
#include "util/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "util/error.h"

namespace irt {
namespace fs = std::filesystem;
namespace {

fs::path folderOf(const fs::path& target) {
    return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

/// Throws Error naming `target` unless `file`, what writing it replaces (resolveLinks), may
/// be replaced: its folder exists, and it is either absent or a regular file.
void requireReplaceableFile(const fs::path& target, const fs::path& file) {
    auto fail = [&](const std::string& why) {
        throw Error(target.string() + ": cannot write: " + why);
    };
    if (target.filename().empty())
        fail("not a file name");
    const fs::path dir = folderOf(file);
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        fail("folder '" + dir.string() + "' does not exist");
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        fail(S_ISDIR(st.st_mode) ? "it is a folder"
                                 : "it is not a regular file (a device, pipe or socket is "
                                   "never replaced)");
}

}  // namespace

fs::path resolveLinks(const fs::path& path) {
    fs::path file = path;
    std::error_code ec;
    for (int links = 0; fs::is_symlink(fs::symlink_status(file, ec)); ++links) {
        if (links == 40)  // the kernel's own limit (ELOOP)
            throw Error(path.string() + ": cannot write: too many levels of symbolic links");
        const fs::path to = fs::read_symlink(file, ec);
        if (ec)
            throw Error(path.string() + ": cannot write: cannot read the link: " + ec.message());
        // Not normalized: "..", after a folder that is itself a link, is the kernel's to read.
        file = to.is_absolute() ? to : folderOf(file) / to;
    }
    return file;
}

void writeFileAtomic(const fs::path& target, std::string_view contents) {
    StagedFile(target, contents).commit();
}

StagedFile::StagedFile(const fs::path& target, std::string_view contents)
    : target_(target), file_(resolveLinks(target)) {
    auto fail = [&](const std::string& why) {
        throw Error(target.string() + ": cannot write: " + why);
    };
    requireReplaceableFile(target, file_);
    const fs::path dir = folderOf(file_);  // the temporary must be on the file's own disk

    // A short name of irt's own, so that a target whose name is near the 255-byte limit
    // still gets one; the extension stays for tools that look at it.
    static std::atomic<unsigned> counter{0};
    fs::path tmp;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        std::string name =
            ".irt-tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
        name += file_.extension().string();
        tmp = dir / name;
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            fail(std::string("cannot create a temporary file: ") + std::strerror(errno));
    }
    if (fd < 0)
        fail("cannot create a temporary file");

    auto abandon = [&](std::string step) {  // "" for the write itself
        const std::string why = (step.empty() ? step : step + ": ") + std::strerror(errno);
        if (fd >= 0)
            ::close(fd);
        ::unlink(tmp.c_str());
        fail(why);
    };
    struct stat old {};
    if (::stat(file_.c_str(), &old) == 0 && S_ISREG(old.st_mode))
        (void)::fchmod(fd, old.st_mode & 07777);  // keep the old file's permissions
    std::size_t written = 0;
    while (written < contents.size()) {
        const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            if (n == 0)
                errno = EIO;
            abandon("");
        }
        written += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0)
        abandon("flushing it to disk");
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0)
        abandon("closing it");
    tmp_ = std::move(tmp);
}

StagedFile::StagedFile(StagedFile&& other) noexcept
    : target_(std::move(other.target_)),
      file_(std::move(other.file_)),
      tmp_(std::exchange(other.tmp_, fs::path())) {}

StagedFile::~StagedFile() {
    if (!tmp_.empty())
        ::unlink(tmp_.c_str());
}

void StagedFile::commit() {
    if (tmp_.empty())
        return;
    const fs::path tmp = std::exchange(tmp_, fs::path());
    if (::rename(tmp.c_str(), file_.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        ::unlink(tmp.c_str());
        throw Error(target_.string() + ": cannot write: renaming it over the old file: " + why);
    }
    const int dirFd = ::open(folderOf(file_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dirFd >= 0) {  // make the rename itself durable; best effort
        (void)::fsync(dirFd);
        ::close(dirFd);
    }
}

}  // namespace irt
