// SPDX-License-Identifier: MIT
#include "studio/patch_command.h"

#include <map>
#include <set>
#include <string>

#include "studio/document.h"

namespace irt::studio {

PatchCommand::PatchCommand(StudioDocument* doc, AppliedEdit edit, const QString& label,
                           const QString& mergeKey, std::optional<ObjectFollow> follow,
                           bool backToStart)
    : doc_(doc),
      edit_(std::move(edit)),
      mergeKey_(mergeKey),
      follow_(std::move(follow)),
      backToStart_(backToStart) {
    setText(label);
}

void PatchCommand::undo() {
    doc_->applyRecorded(edit_.inverse, true,
                        follow_ ? std::optional<ObjectFollow>(inverted(*follow_)) : std::nullopt);
    applied_ = false;
}

void PatchCommand::redo() {
    if (applied_)
        return;
    doc_->applyRecorded(edit_.forward, false, follow_);
    applied_ = true;
}

namespace {

/// Whether every operation of `patches` is a "replace", and no path of one lies inside
/// another's (a camera drag's steps: each replaces some numbers of /camera). Then the
/// replaces commute, and each path's last value is all that a sequence of them sets.
bool onlyIndependentReplaces(std::initializer_list<const Json*> patches) {
    std::set<std::string> paths;
    for (const Json* patch : patches)
        for (const Json& op : *patch) {
            if (op.value("op", "") != "replace")
                return false;
            paths.insert(op.value("path", ""));
        }
    // In sorted order a path is followed directly by those inside it, if any.
    for (auto it = paths.begin(); it != paths.end(); ++it)
        if (auto next = std::next(it); next != paths.end() && next->rfind(*it + "/", 0) == 0)
            return false;
    return true;
}

/// Merges the replaces of `later` into `into`: a path both set takes `later`'s value when
/// `laterWins` (going forward: the newer value) and keeps `into`'s otherwise (going back:
/// the value before either step); a path only `later` sets is added.
void mergeReplaces(Json& into, const Json& later, bool laterWins) {
    std::map<std::string, std::size_t> at;
    for (std::size_t k = 0; k < into.size(); ++k) at[into[k]["path"].get<std::string>()] = k;
    for (const Json& op : later) {
        auto found = at.find(op["path"].get<std::string>());
        if (found == at.end())
            into.push_back(op);
        else if (laterWins)
            into[found->second] = op;
    }
}

}  // namespace

bool PatchCommand::mergeWith(const QUndoCommand* other) {
    auto* next = dynamic_cast<const PatchCommand*>(other);
    if (!next || next->mergeKey_ != mergeKey_)
        return false;
    if (follow_ || next->follow_)
        return false;  // objects added or moved: a step of its own
    edit_.cameraOnly = edit_.cameraOnly && next->edit_.cameraOnly;
    // A drag's steps set the same numbers again and again: the merged step keeps one
    // operation per number, however long the drag (appending made each merge, and the
    // undo, grow with the drag).
    if (onlyIndependentReplaces(
            {&edit_.forward, &edit_.inverse, &next->edit_.forward, &next->edit_.inverse})) {
        mergeReplaces(edit_.forward, next->edit_.forward, true);
        mergeReplaces(edit_.inverse, next->edit_.inverse, false);
        setObsolete(next->backToStart_);  // as below
        return true;
    }
    // Patches are sequences of operations: this one then the next one goes forward, the
    // next one's inverse then this one's goes back.
    for (const Json& op : next->edit_.forward) edit_.forward.push_back(op);
    Json inverse = next->edit_.inverse;
    for (const Json& op : edit_.inverse) inverse.push_back(op);
    edit_.inverse = std::move(inverse);
    // A gesture that ends where it began (a slider dragged back, a colour dialog cancelled
    // after its preview) is no step at all: the stack drops it.
    setObsolete(next->backToStart_);
    return true;
}

}  // namespace irt::studio
