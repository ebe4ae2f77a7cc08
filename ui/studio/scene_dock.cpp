// SPDX-License-Identifier: MIT
#include "studio/scene_dock.h"

#include <QAction>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QMenu>
#include <QToolButton>
#include <QVBoxLayout>

#include "studio/document.h"

namespace irt::studio {

SceneDock::SceneDock(StudioDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    model_ = new SceneTreeModel(doc, this);
    proxy_ = new QSortFilterProxyModel(this);
    proxy_->setSourceModel(model_);
    proxy_->setRecursiveFilteringEnabled(true);
    proxy_->setFilterCaseSensitivity(Qt::CaseInsensitive);
    proxy_->setFilterKeyColumn(-1);

    filter_ = new QLineEdit(this);
    filter_->setPlaceholderText(tr("Filter by name, type or material"));
    filter_->setClearButtonEnabled(true);
    // While a filter is typed every group that holds a match is open, so each match shows;
    // cleared, the groups the user had open are open again (openGroups_).
    connect(filter_, &QLineEdit::textChanged, this, [this](const QString& text) {
        proxy_->setFilterFixedString(text);
        applyOpenGroups();
    });

    view_ = new QTreeView(this);
    view_->setModel(proxy_);
    view_->setHeaderHidden(false);
    view_->setSelectionMode(QAbstractItemView::SingleSelection);
    view_->setDragDropMode(QAbstractItemView::InternalMove);
    view_->setDefaultDropAction(Qt::MoveAction);
    view_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
    view_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
    view_->header()->setStretchLastSection(false);

    auto* add = new QToolButton(this);
    add->setText(tr("Add"));
    add->setPopupMode(QToolButton::InstantPopup);
    auto* addMenu = new QMenu(add);
    for (const QString& type : SceneTreeModel::objectTypes())
        addMenu->addAction(type, this, [this, type] {
            QModelIndex added = model_->addObject(type, selectedSource());
            if (added.isValid())
                view_->setCurrentIndex(proxy_->mapFromSource(added));
        });
    add->setMenu(addMenu);
    auto* duplicate = new QToolButton(this);
    duplicate->setText(tr("Duplicate"));
    connect(duplicate, &QToolButton::clicked, this,
            [this] { model_->duplicateObject(selectedSource()); });
    auto* remove = new QToolButton(this);
    remove->setText(tr("Delete"));
    connect(remove, &QToolButton::clicked, this,
            [this] { model_->removeObject(selectedSource()); });

    // The buttons' actions, for the Edit menu too. Their keys work while the tree has the
    // focus (an open name editor takes Del itself), since the other panels' lists take Del
    // and F2 for their own entries; from the menu they act on the tree's selection.
    auto addAction = [this](const QString& text, const QKeySequence& key, auto&& slot) {
        auto* action = new QAction(text, this);
        action->setShortcut(key);
        action->setShortcutContext(Qt::WidgetShortcut);
        action->setEnabled(false);  // until an object is selected
        connect(action, &QAction::triggered, this, slot);
        view_->addAction(action);
        return action;
    };
    duplicateAction_ = addAction(tr("D&uplicate Object"), QKeySequence(tr("Ctrl+D")),
                                 [this] { model_->duplicateObject(selectedSource()); });
    deleteAction_ = addAction(tr("&Delete Object"), QKeySequence::Delete,
                              [this] { model_->removeObject(selectedSource()); });
    renameAction_ = addAction(tr("Re&name Object"), QKeySequence(Qt::Key_F2), [this] {
        view_->setFocus();
        view_->edit(view_->currentIndex().siblingAtColumn(0));
    });
    duplicate->setToolTip(tr("Duplicate the selected object (Ctrl+D)"));
    remove->setToolTip(tr("Delete the selected object (Del)"));

    // A tool button takes no focus on a click, so a value typed into Properties and not yet
    // committed would stay typed while Duplicate copied or Delete removed the object, and
    // then be lost; taking the focus commits it first, as every push button does.
    for (QToolButton* b : {add, duplicate, remove}) b->setFocusPolicy(Qt::StrongFocus);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(add);
    buttons->addWidget(duplicate);
    buttons->addWidget(remove);
    buttons->addStretch(1);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(filter_);
    layout->addWidget(view_, 1);
    layout->addLayout(buttons);

    connect(view_->selectionModel(), &QItemSelectionModel::currentChanged, this,
            &SceneDock::emitSelection);
    // The user's own opening and closing of groups, not the filter's or a rebuild's.
    const auto track = [this](bool open) {
        return [this, open](const QModelIndex& at) {
            if (applyingOpenGroups_ || !filter_->text().isEmpty())
                return;
            const ObjectPath path = model_->pathOf(proxy_->mapToSource(at));
            if (open)
                openGroups_.insert(path);
            else
                openGroups_.erase(path);
        };
    };
    connect(view_, &QTreeView::expanded, this, track(true));
    connect(view_, &QTreeView::collapsed, this, track(false));
    // A rename (or its undo) keeps the tree's shape and updates the labels in place; the
    // selection is the same object under its new name, and everyone who follows it by
    // name (properties, notes, the viewport's box) must hear the new one.
    connect(model_, &QAbstractItemModel::dataChanged, this, &SceneDock::emitSelection);
    // A rebuild closes every group and drops the selection; both are put back.
    connect(model_, &QAbstractItemModel::modelAboutToBeReset, this, &SceneDock::rememberTreeState);
    connect(model_, &QAbstractItemModel::modelReset, this, &SceneDock::restoreTreeState);
}

void SceneDock::rememberTreeState() {
    selectedBefore_.reset();
    if (selectedSource().isValid())
        selectedBefore_ = model_->pathOf(selectedSource());
}

void SceneDock::applyOpenGroups() {
    applyingOpenGroups_ = true;
    if (!filter_->text().isEmpty()) {
        view_->expandAll();
    } else {
        view_->collapseAll();
        for (const ObjectPath& p : openGroups_)
            if (const QModelIndex at = proxy_->mapFromSource(model_->indexOf(p)); at.isValid())
                view_->expand(at);
    }
    applyingOpenGroups_ = false;
}

void SceneDock::restoreTreeState() {
    const std::optional<ObjectFollow>& follow = doc_->lastFollow();
    // Without a follow (another scene, an edit beyond telling) paths are kept as they are.
    auto after = [&](const ObjectPath& p) -> std::optional<ObjectPath> {
        if (!follow)
            return p;
        auto it = follow->after.find(p);
        return it == follow->after.end() ? std::nullopt : it->second;
    };
    std::set<ObjectPath> open;
    for (const ObjectPath& p : openGroups_)
        if (std::optional<ObjectPath> now = after(p))
            open.insert(*now);
    openGroups_ = std::move(open);
    applyOpenGroups();

    const QString keep = selected_;
    selected_.clear();
    if (follow && follow->added.size() == 1)
        selectPath(follow->added.front());  // Add, Duplicate, or the undo of a Delete
    else if (follow && selectedBefore_)
        selectPath(after(*selectedBefore_).value_or(ObjectPath{}));
    else
        selectObject(keep);  // by name, where it still is
    selectedBefore_.reset();
    if (selected_.isEmpty() && !keep.isEmpty())
        Q_EMIT objectSelected(QString());
}

void SceneDock::selectPath(const ObjectPath& path) {
    const QModelIndex at =
        path.empty() ? QModelIndex() : proxy_->mapFromSource(model_->indexOf(path));
    if (!at.isValid()) {
        view_->clearSelection();
        view_->setCurrentIndex({});
        return;
    }
    // Opened here: scrollTo opens the groups above only while the view is idle, not in
    // the drop of a drag into a closed group.
    for (QModelIndex up = at.parent(); up.isValid(); up = up.parent()) view_->expand(up);
    view_->setCurrentIndex(at);
    view_->scrollTo(at);
}

QModelIndex SceneDock::selectedSource() const {
    return proxy_->mapToSource(view_->currentIndex()).siblingAtColumn(0);
}

ObjectPath SceneDock::selectedPath() const {
    return model_->pathOf(selectedSource());
}

void SceneDock::emitSelection() {
    const bool any = selectedSource().isValid();
    for (QAction* a : {duplicateAction_, deleteAction_, renameAction_}) a->setEnabled(any);
    QString name = model_->objectName(selectedSource());
    if (name == selected_)
        return;
    selected_ = name;
    Q_EMIT objectSelected(name);
}

bool SceneDock::selectObject(const QString& name) {
    if (name.isEmpty()) {
        view_->clearSelection();
        view_->setCurrentIndex({});
        return true;
    }
    // Unnamed objects go by their render-scene name, objects[2].children[0].
    const std::optional<ObjectPath> path =
        findObjectByDisplayName(doc_->description(), name.toStdString());
    if (!path)
        return false;
    QModelIndex at = proxy_->mapFromSource(model_->indexOf(*path));
    if (!at.isValid())
        return false;
    view_->setCurrentIndex(at);
    view_->scrollTo(at);
    return true;
}

}  // namespace irt::studio
