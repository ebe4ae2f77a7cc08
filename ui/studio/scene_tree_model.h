// SPDX-License-Identifier: MIT
//
// SceneTreeModel: the object tree of the open scene (groups, CSG nodes, primitives) as a
// QAbstractItemModel with three columns (name, type, material). It is a view of the
// StudioDocument, rebuilt from the description after every change, and its operations
// (add, duplicate, delete, rename, move by drag and drop) are document edits, so each is
// one undo step and the tree never disagrees with the scene.
#pragma once

#include <QAbstractItemModel>
#include <vector>

#include "edit/scene_edits.h"

namespace irt::studio {

class StudioDocument;

class SceneTreeModel : public QAbstractItemModel {
    Q_OBJECT
public:
    enum Column { NameColumn, TypeColumn, MaterialColumn, ColumnCount };
    static constexpr const char* kMimeType = "application/x-irt-object-path";

    explicit SceneTreeModel(StudioDocument* doc, QObject* parent = nullptr);

    QModelIndex index(int row, int column, const QModelIndex& parent = {}) const override;
    QModelIndex parent(const QModelIndex& child) const override;
    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation o, int role) const override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;
    bool setData(const QModelIndex& index, const QVariant& value, int role) override;
    Qt::DropActions supportedDropActions() const override { return Qt::MoveAction; }
    QStringList mimeTypes() const override { return {kMimeType}; }
    QMimeData* mimeData(const QModelIndexList& indexes) const override;
    bool canDropMimeData(const QMimeData* data, Qt::DropAction action, int row, int column,
                         const QModelIndex& parent) const override;
    bool dropMimeData(const QMimeData* data, Qt::DropAction action, int row, int column,
                      const QModelIndex& parent) override;

    ObjectPath pathOf(const QModelIndex& index) const;
    QModelIndex indexOf(const ObjectPath& path, int column = 0) const;
    /// The name the rest of the studio uses for the object (objectDisplayName).
    QString objectName(const QModelIndex& index) const;

    /// Adds a default primitive or composite of scene-format `type` ("sphere", "group",
    /// ...) under `parent` (a group or CSG node, or the top level when invalid, or the
    /// parent of a primitive). Returns the new object's index, invalid when refused.
    QModelIndex addObject(const QString& type, const QModelIndex& parent);
    bool duplicateObject(const QModelIndex& index);
    bool removeObject(const QModelIndex& index);
    bool renameObject(const QModelIndex& index, const QString& name);
    /// Moves `index` to be child `row` of `newParent` (−1 appends), as a drop does.
    bool moveObject(const QModelIndex& index, const QModelIndex& newParent, int row);

    /// Scene-format types addObject() accepts.
    static QStringList objectTypes();

private:
    struct Node {
        ObjectPath path;
        int parent = -1;  ///< node index, −1 for top-level objects
        std::vector<int> children;
        QString name, type, material;
        bool composite = false;
    };
    void rebuild();
    void refresh();
    int nodeOf(const QModelIndex& index) const;
    const std::vector<int>& childrenOf(int node) const;

    StudioDocument* doc_;
    std::vector<Node> nodes_;
    std::vector<int> roots_;
};

}  // namespace irt::studio
