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

}  // namespace irt
