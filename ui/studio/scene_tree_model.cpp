// SPDX-License-Identifier: MIT
#include "studio/scene_tree_model.h"

#include <QDataStream>
#include <QIODevice>
#include <QMimeData>

#include "studio/document.h"
#include "util/error.h"

namespace irt::studio {

namespace {

QString typeName(const ObjectDesc& o) {
    struct Visitor {
        const ObjectDesc& o;
        QString operator()(const SphereDesc&) const { return "sphere"; }
        QString operator()(const BoxDesc&) const { return "box"; }
        QString operator()(const CylinderDesc&) const { return "cylinder"; }
        QString operator()(const ConeDesc&) const { return "cone"; }
        QString operator()(const DiskDesc&) const { return "disk"; }
        QString operator()(const PolygonDesc&) const { return "polygon"; }
        QString operator()(const CsgDesc& c) const {
            return c.op == CsgOp::Union ? "union" : "intersection";
        }
        QString operator()(const GroupDesc&) const { return "group"; }
    };
    return std::visit(Visitor{o}, o.shape);
}

/// A small default of each type, placed at the origin.
Json defaultObject(const QString& type) {
    auto sphere = [](double x) {
        return Json{{"type", "sphere"}, {"center", {x, 0.0, 0.0}}, {"radius", 0.5}};
    };
    if (type == "sphere")
        return sphere(0.0);
    if (type == "box")
        return {{"type", "box"}, {"min", {-0.5, -0.5, -0.5}}, {"max", {0.5, 0.5, 0.5}}};
    if (type == "cylinder")
        return {{"type", "cylinder"}, {"base", {0, 0, 0}}, {"top", {0, 1, 0}}, {"radius", 0.5}};
    if (type == "cone")
        return {{"type", "cone"}, {"base", {0, 0, 0}}, {"top", {0, 1, 0}}, {"radius", 0.5}};
    if (type == "disk")
        return {{"type", "disk"}, {"center", {0, 0, 0}}, {"normal", {0, 1, 0}}, {"radius", 0.5}};
    if (type == "polygon")
        return {{"type", "polygon"},
                {"vertices", {{-0.5, 0, -0.5}, {0.5, 0, -0.5}, {0.5, 0, 0.5}, {-0.5, 0, 0.5}}}};
    if (type == "group")
        return {{"type", "group"}, {"children", Json::array()}};
    if (type == "union" || type == "intersection")
        return {{"type", type.toStdString()}, {"children", {sphere(-0.25), sphere(0.25)}}};
    throw Error("unknown object type " + type.toStdString());
}

}  // namespace

SceneTreeModel::SceneTreeModel(StudioDocument* doc, QObject* parent)
    : QAbstractItemModel(parent), doc_(doc) {
    rebuild();
    connect(doc_, &StudioDocument::reset, this, [this] {
        beginResetModel();
        rebuild();
        endResetModel();
    });
    connect(doc_, &StudioDocument::changed, this, [this](bool cameraOnly) {
        if (!cameraOnly)
            refresh();
    });
}

QStringList SceneTreeModel::objectTypes() {
    return {"group", "sphere",  "box",   "cylinder",    "cone",
            "disk",  "polygon", "union", "intersection"};
}

void SceneTreeModel::rebuild() {
    nodes_.clear();
    roots_.clear();
    auto visit = [&](auto&& self, const ObjectDesc& o, ObjectPath path, int parent) -> void {
        int id = int(nodes_.size());
        Node n;
        n.path = path;
        n.parent = parent;
        n.name = QString::fromStdString(o.name);
        n.type = typeName(o);
        n.material = QString::fromStdString(o.material);
        n.composite = !o.isPrimitive();
        nodes_.push_back(std::move(n));
        (parent < 0 ? roots_ : nodes_[size_t(parent)].children).push_back(id);
        for (size_t i = 0; i < o.children.size(); ++i) {
            ObjectPath child = path;
            child.push_back(int(i));
            self(self, o.children[i], child, id);
        }
    };
    const auto& objects = doc_->description().objects;
    for (size_t i = 0; i < objects.size(); ++i) visit(visit, objects[i], ObjectPath{int(i)}, -1);
}

void SceneTreeModel::refresh() {
    // Same shape: update the labels in place, so the view keeps selection and expansion.
    std::vector<Node> old = nodes_;
    std::vector<int> oldRoots = roots_;
    rebuild();
    bool sameShape = old.size() == nodes_.size() && oldRoots == roots_;
    for (size_t i = 0; sameShape && i < old.size(); ++i) sameShape = old[i].path == nodes_[i].path;
    // Objects that swapped places (a reorder among siblings of one layout) keep the shape
    // but not the rows: the view's selection and open groups must move with them.
    if (const std::optional<ObjectFollow>& follow = doc_->lastFollow(); sameShape && follow) {
        sameShape = follow->added.empty();
        for (auto it = follow->after.begin(); sameShape && it != follow->after.end(); ++it)
            sameShape = it->second == it->first;
    }
    if (sameShape) {
        // Only the rows whose labels changed: an edit of a material's or a light's values
        // changes none, and every signal costs the filter proxy and the view a pass.
        for (size_t i = 0; i < nodes_.size(); ++i) {
            const Node& a = old[i];
            const Node& b = nodes_[i];
            if (a.name != b.name || a.type != b.type || a.material != b.material ||
                a.composite != b.composite) {
                const QModelIndex row = indexOf(b.path);
                Q_EMIT dataChanged(row, row.siblingAtColumn(ColumnCount - 1));
            }
        }
        return;
    }
    std::swap(old, nodes_);
    std::swap(oldRoots, roots_);
    beginResetModel();
    nodes_ = std::move(old);
    roots_ = std::move(oldRoots);
    endResetModel();
}

int SceneTreeModel::nodeOf(const QModelIndex& index) const {
    return index.isValid() ? int(index.internalId()) : -1;
}

const std::vector<int>& SceneTreeModel::childrenOf(int node) const {
    return node < 0 ? roots_ : nodes_[size_t(node)].children;
}

QModelIndex SceneTreeModel::index(int row, int column, const QModelIndex& parent) const {
    if (column < 0 || column >= ColumnCount || row < 0)
        return {};
    const auto& kids = childrenOf(nodeOf(parent));
    if (size_t(row) >= kids.size())
        return {};
    return createIndex(row, column, quintptr(kids[size_t(row)]));
}

QModelIndex SceneTreeModel::parent(const QModelIndex& child) const {
    int node = nodeOf(child);
    if (node < 0)
        return {};
    int p = nodes_[size_t(node)].parent;
    if (p < 0)
        return {};
    return createIndex(nodes_[size_t(p)].path.back(), 0, quintptr(p));
}

int SceneTreeModel::rowCount(const QModelIndex& parent) const {
    if (parent.isValid() && parent.column() != 0)
        return 0;
    return int(childrenOf(nodeOf(parent)).size());
}

int SceneTreeModel::columnCount(const QModelIndex&) const {
    return ColumnCount;
}

QVariant SceneTreeModel::data(const QModelIndex& index, int role) const {
    int node = nodeOf(index);
    if (node < 0)
        return {};
    const Node& n = nodes_[size_t(node)];
    if (role == Qt::DisplayRole || role == Qt::EditRole) {
        switch (index.column()) {
            case NameColumn:
                if (role == Qt::EditRole)
                    return n.name;
                return n.name.isEmpty() ? QString("(%1 %2)").arg(n.type).arg(n.path.back())
                                        : n.name;
            case TypeColumn:
                return n.type;
            case MaterialColumn:
                return n.material;
        }
    }
    if (role == Qt::ToolTipRole)
        return objectName(index);
    return {};
}

QVariant SceneTreeModel::headerData(int section, Qt::Orientation o, int role) const {
    if (o != Qt::Horizontal || role != Qt::DisplayRole)
        return {};
    switch (section) {
        case NameColumn:
            return tr("Name");
        case TypeColumn:
            return tr("Type");
        case MaterialColumn:
            return tr("Material");
    }
    return {};
}

Qt::ItemFlags SceneTreeModel::flags(const QModelIndex& index) const {
    Qt::ItemFlags f = Qt::ItemIsDropEnabled;
    if (!index.isValid())
        return f;
    f |= Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsDragEnabled;
    if (index.column() == NameColumn)
        f |= Qt::ItemIsEditable;
    if (!nodes_[size_t(nodeOf(index))].composite)
        f &= ~Qt::ItemIsDropEnabled;
    return f;
}

bool SceneTreeModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (role != Qt::EditRole || index.column() != NameColumn)
        return false;
    return renameObject(index, value.toString());
}

ObjectPath SceneTreeModel::pathOf(const QModelIndex& index) const {
    int node = nodeOf(index);
    return node < 0 ? ObjectPath{} : nodes_[size_t(node)].path;
}

QModelIndex SceneTreeModel::indexOf(const ObjectPath& path, int column) const {
    QModelIndex at;
    for (int row : path) {
        at = index(row, 0, at);
        if (!at.isValid())
            return {};
    }
    return column == 0 || !at.isValid() ? at : at.siblingAtColumn(column);
}

QString SceneTreeModel::objectName(const QModelIndex& index) const {
    if (!index.isValid())
        return {};
    return QString::fromStdString(objectDisplayName(doc_->description(), pathOf(index)));
}

QMimeData* SceneTreeModel::mimeData(const QModelIndexList& indexes) const {
    if (indexes.isEmpty())
        return nullptr;
    QByteArray bytes;
    QDataStream out(&bytes, QIODevice::WriteOnly);
    for (int i : pathOf(indexes.first())) out << qint32(i);
    auto* mime = new QMimeData;
    mime->setData(kMimeType, bytes);
    return mime;
}

namespace {
ObjectPath decodePath(const QMimeData* data) {
    ObjectPath path;
    QByteArray bytes = data->data(SceneTreeModel::kMimeType);
    QDataStream in(bytes);
    while (!in.atEnd()) {
        qint32 i = 0;
        in >> i;
        path.push_back(int(i));
    }
    return path;
}
}  // namespace

bool SceneTreeModel::canDropMimeData(const QMimeData* data, Qt::DropAction action, int, int,
                                     const QModelIndex& parent) const {
    if (action != Qt::MoveAction || !data->hasFormat(kMimeType))
        return false;
    ObjectPath from = decodePath(data);
    ObjectPath to = pathOf(parent);
    if (from.empty())
        return false;
    // Not into itself or below itself.
    return !(to.size() >= from.size() && std::equal(from.begin(), from.end(), to.begin()));
}

bool SceneTreeModel::dropMimeData(const QMimeData* data, Qt::DropAction action, int row, int,
                                  const QModelIndex& parent) {
    if (!canDropMimeData(data, action, row, 0, parent))
        return false;
    moveObject(indexOf(decodePath(data)), parent, row);
    // The document moved the object; returning false keeps the view from removing the
    // source rows a second time.
    return false;
}

QModelIndex SceneTreeModel::addObject(const QString& type, const QModelIndex& parentIndex) {
    QModelIndex parent = parentIndex.siblingAtColumn(0);
    if (parent.isValid() && !nodes_[size_t(nodeOf(parent))].composite)
        parent = parent.parent();
    ObjectPath parentPath = pathOf(parent);
    Json object;
    try {
        object = defaultObject(type);
    } catch (const Error& e) {
        Q_EMIT doc_->errorOccurred(QString::fromStdString(e.what()));
        return {};
    }
    object["name"] = uniqueName(type.toStdString(), objectNames(doc_->description()));
    // A primitive takes the material of its nearest ancestor that names one. Where none
    // does, the new object names one itself: the first there is, or in a scene with none
    // (File > New) a default one, added in the same undo step.
    const SceneDescription& scene = doc_->description();
    bool inherits = false;
    for (std::size_t depth = 1; depth <= parentPath.size() && !inherits; ++depth) {
        const ObjectDesc* up = findObject(
            scene, ObjectPath(parentPath.begin(), parentPath.begin() + std::ptrdiff_t(depth)));
        inherits = up && !up->material.empty();
    }
    const auto& materials = scene.materials;
    Json patch = Json::array();
    if (!inherits) {
        if (materials.empty()) {
            patch = setValuePatch(doc_->json(), "/materials/default", Json::object());
            object["material"] = "default";
        } else {
            object["material"] = materials.begin()->first;
        }
    }
    for (const Json& op : addObjectPatch(doc_->json(), parentPath, object)) patch.push_back(op);
    if (!doc_->applyEdit(patch, tr("Add %1").arg(type)))
        return {};
    const auto& kids = childrenOf(nodeOf(indexOf(parentPath)));
    return index(int(kids.size()) - 1, 0, indexOf(parentPath));
}

bool SceneTreeModel::duplicateObject(const QModelIndex& index) {
    if (!index.isValid())
        return false;
    return doc_->applyEdit(duplicateObjectPatch(doc_->scene(), pathOf(index)),
                           tr("Duplicate %1").arg(objectName(index)));
}

bool SceneTreeModel::removeObject(const QModelIndex& index) {
    if (!index.isValid())
        return false;
    return doc_->applyEdit(deleteObjectPatch(doc_->scene(), pathOf(index)),
                           tr("Delete %1").arg(objectName(index)));
}

bool SceneTreeModel::renameObject(const QModelIndex& index, const QString& name) {
    if (!index.isValid())
        return false;
    if (name.trimmed().isEmpty()) {  // a slip, not a way to unname: names find objects
        Q_EMIT doc_->errorOccurred(tr("Rename %1: a name cannot be blank").arg(objectName(index)));
        return false;
    }
    return doc_->applyEdit(
        [&] {
            return renameObjectPatch(doc_->scene(), pathOf(index), name.trimmed().toStdString());
        },
        tr("Rename %1 to %2").arg(objectName(index), name));
}

bool SceneTreeModel::moveObject(const QModelIndex& index, const QModelIndex& newParent, int row) {
    if (!index.isValid())
        return false;
    return doc_->applyEdit(
        [&] { return moveObjectPatch(doc_->json(), pathOf(index), pathOf(newParent), row); },
        tr("Move %1").arg(objectName(index)));
}

}  // namespace irt::studio
