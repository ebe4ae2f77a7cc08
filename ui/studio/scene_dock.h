// SPDX-License-Identifier: MIT
//
// SceneDock: the Scene panel. A filterable tree over SceneTreeModel (through a recursive
// QSortFilterProxyModel) with add, duplicate and delete buttons, in-place rename and
// drag-and-drop reparenting. It reports the selected object by name and follows selection
// requests from elsewhere (a pick in the viewport).
#pragma once

#include <QAction>
#include <QLineEdit>
#include <QSortFilterProxyModel>
#include <QTreeView>
#include <QWidget>
#include <optional>
#include <set>

#include "studio/scene_tree_model.h"

namespace irt::studio {

class SceneDock : public QWidget {
    Q_OBJECT
public:
    SceneDock(StudioDocument* doc, QWidget* parent = nullptr);

    SceneTreeModel* model() const { return model_; }
    QSortFilterProxyModel* proxy() const { return proxy_; }
    QTreeView* view() const { return view_; }
    QLineEdit* filter() const { return filter_; }
    /// The selected object's path, or {} when nothing is selected.
    ObjectPath selectedPath() const;
    /// Duplicate (Ctrl+D), delete (Del) and rename (F2) the selected object: the buttons'
    /// and the Edit menu's actions, enabled while an object is selected. Their keys work
    /// while the tree has the focus.
    QAction* duplicateAction() const { return duplicateAction_; }
    QAction* deleteAction() const { return deleteAction_; }
    QAction* renameAction() const { return renameAction_; }

public Q_SLOTS:
    /// Selects the object called `name` (empty: none). False when no object has that name.
    bool selectObject(const QString& name);

Q_SIGNALS:
    void objectSelected(const QString& name);

private:
    QModelIndex selectedSource() const;
    void emitSelection();
    void rememberTreeState();
    /// After a rebuild: the same groups open and the same object selected, where the edit
    /// took them (StudioDocument::lastFollow); an edit that added one object selects it.
    void restoreTreeState();
    /// Opens the groups of openGroups_ and closes the others; with a filter, opens all.
    void applyOpenGroups();
    void selectPath(const ObjectPath& path);

    StudioDocument* doc_;
    SceneTreeModel* model_;
    QSortFilterProxyModel* proxy_;
    QTreeView* view_;
    QLineEdit* filter_;
    QString selected_;
    /// The groups the user has open, by their paths: kept while a filter hides them or
    /// opens others, and taken along by every edit (restoreTreeState).
    std::set<ObjectPath> openGroups_;
    bool applyingOpenGroups_ = false;
    /// Across a rebuild of the tree (modelAboutToBeReset to modelReset): the object that
    /// was selected, by its path before.
    std::optional<ObjectPath> selectedBefore_;
    QAction* duplicateAction_;
    QAction* deleteAction_;
    QAction* renameAction_;
};

}  // namespace irt::studio
