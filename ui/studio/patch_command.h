// SPDX-License-Identifier: MIT
//
// PatchCommand: one undo step, a recorded edit (forward and inverse JSON patches) of a
// StudioDocument. The edit is applied before the command is pushed, so the first redo()
// that QUndoStack makes does nothing. Commands with the same merge key merge, which is
// how one slider drag becomes one step.
#pragma once

#include <QString>
#include <QUndoCommand>

#include <optional>

#include "edit/object_follow.h"
#include "edit/scene_document.h"

namespace irt::studio {

class StudioDocument;

class PatchCommand : public QUndoCommand {
public:
    static constexpr int kMergeId = 0x1e17;

    /// `follow`: where the edit took the tree's objects, if it moved any. `backToStart`:
    /// this step, merged into the gesture before it, brings the scene back to where the
    /// gesture began, so the merged step is no step (obsolete, dropped by the stack).
    PatchCommand(StudioDocument* doc, AppliedEdit edit, const QString& label,
                 const QString& mergeKey, std::optional<ObjectFollow> follow = std::nullopt,
                 bool backToStart = false);

    const QString& mergeKey() const { return mergeKey_; }

    void undo() override;
    void redo() override;
    int id() const override { return mergeKey_.isEmpty() ? -1 : kMergeId; }
    bool mergeWith(const QUndoCommand* other) override;

    const AppliedEdit& edit() const { return edit_; }

private:
    StudioDocument* doc_;
    AppliedEdit edit_;
    QString mergeKey_;
    std::optional<ObjectFollow> follow_;
    bool backToStart_ = false;
    bool applied_ = true;  ///< the edit is in the document (skip the first redo)
};

}  // namespace irt::studio
