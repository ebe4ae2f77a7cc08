// SPDX-License-Identifier: MIT
//
// PropertiesDock: a generic editor for the selected object, built from its JSON: name,
// material, transform, then every parameter of its type (numbers as fields, vectors as
// three fields, polygon vertices one row each). Each field edit is one document edit of
// the key it shows, so the editor needs no knowledge of the individual shapes.
#pragma once

#include <QFormLayout>
#include <QWidget>

#include "edit/scene_edits.h"

namespace irt::studio {

class StudioDocument;

class PropertiesDock : public QWidget {
    Q_OBJECT
public:
    PropertiesDock(StudioDocument* doc, QWidget* parent = nullptr);

public Q_SLOTS:
    /// Shows the object with this display name (empty: nothing).
    void showObject(const QString& name);

private:
    /// Builds the rows anew (buildRows); the field that had the focus hands it to its twin
    /// in the new rows, so an undo from the keyboard leaves the user where they were.
    void rebuild();
    void buildRows();
    /// Rebuilds once control is back in the event loop: from inside a field's own signal
    /// (its focus-out, its Return), rebuilding at once would delete the field under it.
    void scheduleRebuild();
    void edit(const std::string& pointer, const Json& value, const QString& label);
    void addRow(const QString& label, QWidget* field);
    /// What the rows show of the scene: the object's place, title and JSON, and the
    /// materials it may choose. An edit that leaves it alone (another object's, a
    /// material's values, a light's) needs no new rows.
    Json shownNow() const;
    Json shownAt(const std::optional<ObjectPath>& path) const;  ///< shownNow() of a resolved name

    StudioDocument* doc_;
    QString name_;
    std::optional<ObjectPath> path_;
    Json shown_;  ///< shownNow() when the rows were built
    QWidget* form_ = nullptr;
    QFormLayout* layout_ = nullptr;
    bool editing_ = false;  ///< the change being announced is our own edit
    bool rebuildPending_ = false;
};

}  // namespace irt::studio
