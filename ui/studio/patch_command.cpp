// SPDX-License-Identifier: MIT
#include "studio/patch_command.h"

#include "studio/document.h"

namespace irt::studio {

PatchCommand::PatchCommand(StudioDocument* doc, AppliedEdit edit, const QString& label,
                           const QString& mergeKey)
    : doc_(doc), edit_(std::move(edit)), mergeKey_(mergeKey) {
    setText(label);
}

void PatchCommand::undo() {
    doc_->applyRecorded(edit_.inverse, true);
    applied_ = false;
}

void PatchCommand::redo() {
    if (applied_)
        return;
    doc_->applyRecorded(edit_.forward, false);
    applied_ = true;
}

bool PatchCommand::mergeWith(const QUndoCommand* other) {
    auto* next = dynamic_cast<const PatchCommand*>(other);
    if (!next || next->mergeKey_ != mergeKey_)
        return false;
    // Patches are sequences of operations: this one then the next one goes forward, the
    // next one's inverse then this one's goes back.
    for (const Json& op : next->edit_.forward) edit_.forward.push_back(op);
    Json inverse = next->edit_.inverse;
    for (const Json& op : edit_.inverse) inverse.push_back(op);
    edit_.inverse = std::move(inverse);
    edit_.cameraOnly = edit_.cameraOnly && next->edit_.cameraOnly;
    return true;
}

}  // namespace irt::studio
