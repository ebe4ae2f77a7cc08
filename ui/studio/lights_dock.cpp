// SPDX-License-Identifier: MIT
#include "studio/lights_dock.h"

#include <QFormLayout>
#include <QHBoxLayout>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <glm/geometric.hpp>

#include "studio/document.h"
#include "studio/widgets.h"

namespace irt::studio {

LightsDock::LightsDock(StudioDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    list_ = new QListWidget(this);
    auto* addPoint = new QPushButton(tr("Add point"), this);
    auto* addSun = new QPushButton(tr("Add directional"), this);
    auto* remove = new QPushButton(tr("Delete"), this);
    editor_ = new QWidget(this);
    auto* form = new QFormLayout(editor_);
    name_ = new QLineEdit(editor_);
    type_ = new ChoiceField(editor_);
    type_->addItem(tr("Point"), "point");
    type_->addItem(tr("Directional"), "directional");
    position_ = new Vec3Edit(editor_);
    color_ = new ColorEdit(editor_);
    falloff_ = new ChoiceField(editor_);
    falloff_->addItem(tr("None"), "none");
    falloff_->addItem(tr("Inverse square"), "inverse_square");
    form->addRow(tr("Name"), name_);
    form->addRow(tr("Type"), type_);
    form->addRow(tr("Position / direction"), position_);
    form->addRow(tr("Colour"), color_);
    form->addRow(tr("Falloff"), falloff_);

    layOutListDock(this, list_, {addPoint, addSun, remove}, editor_);
    addKeyFor(list_, QKeySequence::Delete, remove);

    auto add = [this](bool point) {
        std::set<std::string> taken;
        for (const LightDesc& l : doc_->description().lights) taken.insert(l.name);
        std::string name = uniqueName(point ? "lamp" : "sun", taken);
        Json light = point ? Json{{"name", name},
                                  {"type", "point"},
                                  {"position", {0, 3, 0}},
                                  {"color", {1, 1, 1}}}
                           : Json{{"name", name},
                                  {"type", "directional"},
                                  {"direction", {0, -1, 0}},
                                  {"color", {1, 1, 1}}};
        if (doc_->applyEdit(appendPatch(doc_->json(), "/lights", light),
                            tr("Add light %1").arg(QString::fromStdString(name))))
            list_->setCurrentRow(list_->count() - 1);
    };
    connect(addPoint, &QPushButton::clicked, this, [add] { add(true); });
    connect(addSun, &QPushButton::clicked, this, [add] { add(false); });
    connect(remove, &QPushButton::clicked, this, [this] {
        if (list_->currentRow() >= 0)
            edit(removeValuePatch(doc_->json(), pointer()), tr("Delete light"));
    });
    connect(name_, &QLineEdit::editingFinished, this, [this] {
        if (list_->currentRow() < 0)
            return;
        // Spaces around a name are trimmed, as every other rename does.
        const QString name = name_->text().trimmed();
        if (name != name_->text())
            name_->setText(name);
        edit(setValuePatch(doc_->json(), pointer() + "/name", name.toStdString()),
             tr("Rename light"));
    });
    connect(type_, &QComboBox::activated, this, [this](int) {
        int row = list_->currentRow();
        if (row < 0)
            return;
        const SceneDescription& scene = doc_->description();
        const LightDesc& l = scene.lights[size_t(row)];
        const bool point = type_->currentData().toString() == "point";
        if (point == (l.type == LightDesc::Type::Point))
            return;  // the same type: nothing to rebuild (a falloff would be lost)
        // The new kind of light keeps the old one's place in the picture: a point light up
        // the sun's direction from what the camera looks at, as far as the camera is; a sun
        // shining from the lamp towards it.
        const CameraDesc& camera = scene.camera;
        Json light = {{"name", l.name}, {"type", point ? "point" : "directional"}};
        if (point) {
            light["position"] =
                vec3Json(camera.target -
                         glm::normalize(l.direction) * glm::length(camera.eye - camera.target));
        } else {
            const Vec3 towards = camera.target - l.position;
            light["direction"] =
                vec3Json(glm::length(towards) > 0.0 ? towards : Vec3(0.0, -1.0, 0.0));
        }
        light["color"] = vec3Json(l.color);
        edit(setValuePatch(doc_->json(), pointer(), light), tr("Light type"));
        showLight();
    });
    connect(position_, &Vec3Edit::edited, this, [this](const Vec3& v, int) {
        int row = list_->currentRow();
        if (row < 0)
            return;
        bool point = doc_->description().lights[size_t(row)].type == LightDesc::Type::Point;
        edit(setValuePatch(doc_->json(), pointer() + (point ? "/position" : "/direction"),
                           vec3Json(v)),
             point ? tr("Light position") : tr("Light direction"));
    });
    connect(color_, &ColorEdit::edited, this, [this](const Color& c, int gesture) {
        if (list_->currentRow() >= 0)
            edit(setValuePatch(doc_->json(), pointer() + "/color", vec3Json(c)), tr("Light colour"),
                 QString::fromStdString(pointer()) + "#" + QString::number(gesture));
    });
    connect(falloff_, &QComboBox::activated, this, [this](int) {
        if (list_->currentRow() < 0)
            return;
        std::string f = falloff_->currentData().toString().toStdString();
        edit(f == "none" ? removeValuePatch(doc_->json(), pointer() + "/falloff")
                         : setValuePatch(doc_->json(), pointer() + "/falloff", f),
             tr("Light falloff"));
    });
    connect(list_, &QListWidget::currentRowChanged, this, &LightsDock::showLight);
    refreshOnChange(this, doc_, {"lights"}, &editing_, [this] { refreshList(); });
    refreshList();
}

std::string LightsDock::pointer() const {
    return "/lights/" + std::to_string(list_->currentRow());
}

void LightsDock::edit(const Json& patch, const QString& label, const QString& mergeKey) {
    editing_ = true;
    bool ok = doc_->applyEdit(patch, label, mergeKey);
    editing_ = false;
    if (!ok || list_->count() != int(doc_->description().lights.size()))
        refreshList();
    else if (auto* item = list_->currentItem())
        item->setText(
            QString::fromStdString(doc_->description().lights[size_t(list_->currentRow())].name));
}

void LightsDock::refreshList() {
    int keep = list_->currentRow();
    {
        QSignalBlocker block(list_);
        list_->clear();
        for (const LightDesc& l : doc_->description().lights)
            list_->addItem(QString::fromStdString(l.name));
        list_->setCurrentRow(std::min(std::max(keep, list_->count() ? 0 : -1), list_->count() - 1));
    }
    showLight();
}

void LightsDock::showLight() {
    int row = list_->currentRow();
    const auto& lights = doc_->description().lights;
    editor_->setEnabled(row >= 0 && size_t(row) < lights.size());
    if (!editor_->isEnabled())
        return;
    const LightDesc& l = lights[size_t(row)];
    QSignalBlocker b1(name_), b2(type_), b3(falloff_);
    name_->setText(QString::fromStdString(l.name));
    bool point = l.type == LightDesc::Type::Point;
    type_->setCurrentIndex(point ? 0 : 1);
    position_->setValue(point ? l.position : l.direction);
    color_->setValue(l.color);
    falloff_->setCurrentIndex(l.falloff == LightDesc::Falloff::InverseSquare ? 1 : 0);
    falloff_->setEnabled(point);
}

}  // namespace irt::studio
