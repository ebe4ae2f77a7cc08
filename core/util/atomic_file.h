// SPDX-License-Identifier: MIT
//
// Atomic file replacement, as QSaveFile does it: write to a temporary file in the target's
// folder, flush it to disk, then rename it over the target. A failure at any step leaves
// the old file untouched and removes the temporary.
#pragma once

#include <filesystem>
#include <string_view>

namespace irt {

class AtomicFile {
public:
    /// Picks a temporary path next to `target`, keeping its extension (so that writers that
    /// choose a format by extension still work). Throws Error if the folder is missing.
    explicit AtomicFile(std::filesystem::path target);
    ~AtomicFile();  ///< removes the temporary unless committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::filesystem::path& tempPath() const { return temp_; }
    const std::filesystem::path& target() const { return target_; }
    /// fsyncs the temporary and renames it over the target. Throws Error naming the target.
    void commit();

private:
    std::filesystem::path target_;
    std::filesystem::path temp_;
    bool committed_ = false;
};

/// Replaces `target` with `contents` atomically. Throws Error naming the file.
void writeFileAtomic(const std::filesystem::path& target, std::string_view contents);

}  // namespace irt
