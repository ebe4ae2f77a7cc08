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
/// rename is flushed to disk too. An existing target that is not a regular file (a
/// folder, a device, a pipe, or a link to one) is never replaced. Throws Error naming the
/// file, and saying why.
void writeFileAtomic(const std::filesystem::path& target, std::string_view contents);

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
    std::filesystem::path target_, tmp_;  ///< tmp_ empty once committed or moved from
};

}  // namespace irt
