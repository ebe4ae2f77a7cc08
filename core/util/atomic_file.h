// SPDX-License-Identifier: MIT
//
// Atomic file replacement, as QSaveFile does it: write to a temporary file in the target's
// folder, flush it to disk, then rename it over the target. Every file irt writes (images,
// stats, scenes) goes through here. A failure at any step leaves the old file untouched and
// removes the temporary.
#pragma once

#include <filesystem>
#include <string_view>

namespace irt {

/// Replaces `target` with `contents` atomically, keeping an old file's permissions; the
/// rename is flushed to disk too. A target that is a symbolic link keeps it: the file the
/// link points to is replaced (resolveLinks), as an editor saves through a link. An
/// existing target that is not a regular file (a folder, a device, a pipe, or a link to
/// one) is never replaced. Throws Error naming the file, and saying why.
void writeFileAtomic(const std::filesystem::path& target, std::string_view contents);

/// The file that writing `path` replaces: `path` itself, or, while it is a symbolic link,
/// what the link names (read relative to the link's folder; a dangling link's target too).
/// Throws Error naming `path` on a loop or a link that cannot be read.
std::filesystem::path resolveLinks(const std::filesystem::path& path);

/// The first half of writeFileAtomic: the contents written beside the target and flushed,
/// the target not yet replaced. commit() renames it into place; destroyed uncommitted, it
/// removes its temporary and the target stays as it was. A command with several outputs
/// (an image, its debug views, its statistics) stages them all and commits them only once
/// every one is written, so a failure to write any leaves every old file as it was.
class StagedFile {
public:
    StagedFile(const std::filesystem::path& target, std::string_view contents);
    StagedFile(StagedFile&& other) noexcept;
    StagedFile& operator=(StagedFile&&) = delete;
    StagedFile(const StagedFile&) = delete;
    StagedFile& operator=(const StagedFile&) = delete;
    ~StagedFile();

    /// Renames the staged contents over the target (once); throws Error naming the file.
    void commit();
    const std::filesystem::path& target() const { return target_; }

private:
    std::filesystem::path target_;  ///< as given, for messages
    std::filesystem::path file_;    ///< resolveLinks(target_): what the rename replaces
    std::filesystem::path tmp_;     ///< beside file_; empty once committed or moved from
};

}  // namespace irt
