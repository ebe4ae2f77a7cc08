// SPDX-License-Identifier: MIT
//
// AnnotationsDock: notes pinned to an object or to a world point, each with an optional
// saved view (an entry of the scene's `views`). Notes can be added on the selected object
// or at a point, edited, given the current camera as their view, and deleted; they are
// saved in the scene file. Selecting one emits annotationSelected for the viewport to fly
// to its view and highlight its pin.
#pragma once

#include <QComboBox>
#include <QLineEdit>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QWidget>
#include <optional>
#include <set>
#include <string>

#include "edit/scene_edits.h"
#include "studio/viewport_link.h"

namespace irt::studio {

class StudioDocument;
class Vec3Edit;

class AnnotationsDock : public QWidget {
    Q_OBJECT
public:
    AnnotationsDock(StudioDocument* doc, QWidget* parent = nullptr);

    QListWidget* list() const { return list_; }
    /// Adds a note pinned to `object` (a name), or at `position` when `object` is empty. An
    /// object without a name (`object` is then its render name, objects[2].children[0])
    /// gets one after its type, sphere_2, in the same undoable step, since a note names the
    /// object it is pinned to; objectNamed then says which.
    bool addNote(const QString& text, const QString& object, const Vec3& position);
    /// Saves the document's camera as a new view and makes it the current note's view.
    bool saveCurrentView();
    /// Puts text typed into the note's field into the document (one undoable edit), as
    /// "Apply text" does; the field also commits when it loses focus and before another
    /// note is shown. False when the document refused it.
    bool commitText();
    /// Text typed into a note that the document does not have yet.
    bool hasUncommittedText() const;
    /// The patch that commitText() would apply; none when there is nothing to commit.
    std::optional<Json> uncommittedTextPatch() const;

public Q_SLOTS:
    /// The object new notes are pinned to (the Scene panel's selection).
    void setSelectedObject(const QString& name);

Q_SIGNALS:
    void annotationSelected(const irt::studio::AnnotationFocus& focus);
    /// addNote named the object it pinned a note to (it had no name): the selection follows.
    void objectNamed(const QString& name);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void refreshList();
    int noteIndex(const std::string& id) const;
    void showNote();
    /// Refills "Pinned to" with the scene's object names, if they are not what it shows.
    void fillObjects();
    void emitFocus();
    bool edit(const Json& patch, const QString& label);
    std::string pointer() const;

    StudioDocument* doc_;
    QListWidget* list_;
    QWidget* editor_;
    QPlainTextEdit* text_;
    QLineEdit* author_;
    QComboBox *object_, *view_;
    Vec3Edit* position_;
    QString selectedObject_;
    QPushButton* addOnObject_;  ///< "Note on selection": enabled while an object is selected
    bool editing_ = false;
    std::string textNote_;                ///< the id of the note whose text the field shows
    std::set<std::string> shownObjects_;  ///< the names "Pinned to" offers
};

}  // namespace irt::studio
