// SPDX-License-Identifier: MIT
#include "studio/views_dock.h"

#include <QPushButton>
#include <QSignalBlocker>

#include "edit/scene_edits.h"
#include "studio/document.h"
#include "studio/widgets.h"

namespace irt::studio {

ViewsDock::ViewsDock(StudioDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    list_ = new QListWidget(this);
    // A double-click looks through the view; F2 renames it.
    list_->setEditTriggers(QAbstractItemView::EditKeyPressed);
    auto* go = new QPushButton(tr("Go to"), this);
    go->setObjectName("goToView");
    auto* save = new QPushButton(tr("Save current camera"), this);
    save->setObjectName("saveView");
    auto* update = new QPushButton(tr("Update"), this);
    update->setObjectName("updateView");
    update->setToolTip(tr("Set the selected view to the current camera"));
    auto* remove = new QPushButton(tr("Delete"), this);
    remove->setObjectName("deleteView");
    camera_ = new QLabel(this);
    camera_->setWordWrap(true);
    camera_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layOutListDock(this, list_, {go, save, update, remove}, camera_);
    addKeyFor(list_, QKeySequence::Delete, remove);

    auto goTo = [this] {
        if (const std::optional<size_t> i = currentIndex())
            Q_EMIT viewChosen(doc_->description().views[*i].camera);
    };
    connect(go, &QPushButton::clicked, this, goTo);
    connect(list_, &QListWidget::itemActivated, this, goTo);
    connect(save, &QPushButton::clicked, this, &ViewsDock::saveCurrentCamera);
    connect(update, &QPushButton::clicked, this, [this] {
        const std::optional<size_t> i = currentIndex();
        if (!i)
            return;
        doc_->applyEdit(setValuePatch(doc_->json(), "/views/" + std::to_string(*i) + "/camera",
                                      cameraJson(doc_->description().camera)),
                        tr("Update view %1").arg(currentView()));
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        const QString v = currentView();
        if (!v.isEmpty())
            doc_->applyEdit([&] { return deleteViewPatch(doc_->scene(), v.toStdString()); },
                            tr("Delete view %1").arg(v));
    });
    // The notes that show the view follow its new name.
    makeRenameable(
        list_, doc_, tr("view"),
        [this](const std::string& from, const std::string& to) {
            return renameViewPatch(doc_->scene(), from, to);
        },
        [this] { refreshList(); });
    connect(list_, &QListWidget::currentRowChanged, this, &ViewsDock::showView);
    refreshOnChange(this, doc_, {"views"}, nullptr, [this] { refreshList(); });
    refreshList();
}

QString ViewsDock::currentView() const {
    return currentName(list_);
}

std::optional<size_t> ViewsDock::currentIndex() const {
    const SceneDescription& scene = doc_->description();
    const ViewDesc* v = scene.findView(currentView().toStdString());
    return v ? std::optional<size_t>(size_t(v - scene.views.data())) : std::nullopt;
}

void ViewsDock::selectView(const QString& name) {
    selectName(list_, name);
}

bool ViewsDock::saveCurrentCamera() {
    std::string name;
    const Json patch = addViewPatch(doc_->scene(), doc_->description().camera, &name);
    const bool ok = doc_->applyEdit(patch, tr("Save view %1").arg(QString::fromStdString(name)));
    if (ok)
        selectView(QString::fromStdString(name));
    return ok;
}

void ViewsDock::refreshList() {
    std::vector<std::string> names;
    for (const ViewDesc& v : doc_->description().views) names.push_back(v.name);
    fillNamedList(list_, names);
    showView();
}

void ViewsDock::showView() {
    const std::optional<size_t> i = currentIndex();
    if (!i) {
        camera_->setText(tr("No saved views: Save current camera adds one."));
        return;
    }
    const CameraDesc& c = doc_->description().views[*i].camera;
    camera_->setText(tr("eye %1, looking at %2, field of view %3°")
                         .arg(vec3Text(c.eye), vec3Text(c.target))
                         .arg(c.fovYDeg, 0, 'g', 4));
}

}  // namespace irt::studio
