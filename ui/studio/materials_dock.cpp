// SPDX-License-Identifier: MIT
#include "studio/materials_dock.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "studio/document.h"
#include "studio/textures_dock.h"
#include "studio/widgets.h"

namespace irt::studio {

MaterialsDock::MaterialsDock(StudioDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    list_ = new QListWidget(this);
    auto* add = new QPushButton(tr("Add"), this);
    auto* remove = new QPushButton(tr("Delete"), this);
    editor_ = new QWidget(this);
    auto* form = new QFormLayout(editor_);
    diffuse_ = new ColorEdit(editor_);
    specular_ = new ColorEdit(editor_);
    reflect_ = new ColorEdit(editor_, 1.0);  // fractions of the light: at most 1
    transmit_ = new ColorEdit(editor_, 1.0);
    // The sliders cover the usual values; the fields take any the format allows
    // (σ ≥ kMinRoughness, η > 0: an η below 1 is a medium optically thinner than its
    // outside).
    roughness_ = new SliderSpin(kMinRoughness, 1.0, editor_);
    roughness_->setFieldRange(kMinRoughness, 1e6);
    ior_ = new SliderSpin(1.0, 3.0, editor_);
    ior_->setFieldRange(1e-6, 1e6);
    texture_ = new ChoiceField(editor_);
    auto* textureFile = new QPushButton(tr("File…"), editor_);
    textureFile->setObjectName("textureFile");
    auto* textureRow = new QHBoxLayout;
    textureRow->addWidget(texture_, 1);
    textureRow->addWidget(textureFile);
    form->addRow(tr("Diffuse ρd"), diffuse_);
    form->addRow(tr("Specular ρs"), specular_);
    form->addRow(tr("Roughness σ"), roughness_);
    form->addRow(tr("Reflect kr"), reflect_);
    form->addRow(tr("Transmit kt"), transmit_);
    form->addRow(tr("Index η"), ior_);
    form->addRow(tr("Texture"), textureRow);

    layOutListDock(this, list_, {add, remove}, editor_);
    addKeyFor(list_, QKeySequence::Delete, remove);

    auto colour = [this](ColorEdit* edit, const char* key) {
        connect(edit, &ColorEdit::edited, this,
                [this, key](const Color& c, int gesture) { setKey(key, vec3Json(c), gesture); });
    };
    colour(diffuse_, "diffuse");
    colour(specular_, "specular");
    colour(reflect_, "reflect");
    colour(transmit_, "transmit");
    connect(roughness_, &SliderSpin::edited, this,
            [this](double v, int gesture) { setKey("roughness", v, gesture); });
    connect(ior_, &SliderSpin::edited, this,
            [this](double v, int gesture) { setKey("ior", v, gesture); });
    connect(texture_, &QComboBox::activated, this, [this](int) {
        QString t = texture_->currentData().toString();
        setKey("texture", t.isEmpty() ? Json() : Json(t.toStdString()), nextGesture());
    });
    connect(textureFile, &QPushButton::clicked, this, &MaterialsDock::addTextureFile);
    connect(add, &QPushButton::clicked, this, [this] {
        std::set<std::string> taken;
        for (const auto& [m, _] : doc_->description().materials) taken.insert(m);
        std::string name = uniqueName("material", taken);
        if (doc_->applyEdit(
                setValuePatch(doc_->json(), "/materials/" + pointerToken(name), Json::object()),
                tr("Add material %1").arg(QString::fromStdString(name))))
            selectMaterial(QString::fromStdString(name));
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        QString m = currentMaterial();
        if (!m.isEmpty())
            doc_->applyEdit([&] { return deleteMaterialPatch(doc_->scene(), m.toStdString()); },
                            tr("Delete material %1").arg(m));
    });
    // The objects that use the material follow its new name.
    makeRenameable(
        list_, doc_, tr("material"),
        [this](const std::string& from, const std::string& to) {
            return renameMaterialPatch(doc_->scene(), from, to);
        },
        [this] { refreshList(); });
    connect(list_, &QListWidget::currentRowChanged, this, &MaterialsDock::showMaterial);
    refreshOnChange(this, doc_, {"materials", "textures"}, &editing_, [this] { refreshList(); });
    refreshList();
}

QString MaterialsDock::currentMaterial() const {
    return currentName(list_);
}

void MaterialsDock::selectMaterial(const QString& name) {
    selectName(list_, name);
}

void MaterialsDock::refreshList() {
    std::vector<std::string> names;
    for (const auto& [name, _] : doc_->description().materials) names.push_back(name);
    fillNamedList(list_, names);
    showMaterial();
}

void MaterialsDock::showMaterial() {
    QString name = currentMaterial();
    auto it = doc_->description().materials.find(name.toStdString());
    editor_->setEnabled(it != doc_->description().materials.end());
    {
        QSignalBlocker block(texture_);
        texture_->clear();
        texture_->addItem(tr("(none)"), QString());
        for (const auto& [t, _] : doc_->description().textures)
            texture_->addItem(QString::fromStdString(t), QString::fromStdString(t));
    }
    if (!editor_->isEnabled())
        return;
    const MaterialDesc& m = it->second;
    diffuse_->setValue(m.diffuse);
    specular_->setValue(m.specular);
    reflect_->setValue(m.reflect);
    transmit_->setValue(m.transmit);
    roughness_->setValue(m.roughness);
    ior_->setValue(m.ior);
    QSignalBlocker block(texture_);
    texture_->setCurrentIndex(std::max(0, texture_->findData(QString::fromStdString(m.texture))));
}

void MaterialsDock::setKey(const char* key, const Json& value, int gesture) {
    QString name = currentMaterial();
    if (name.isEmpty())
        return;
    std::string pointer = "/materials/" + pointerToken(name.toStdString()) + "/" + key;
    Json patch = value.is_null() ? removeValuePatch(doc_->json(), pointer)
                                 : setValuePatch(doc_->json(), pointer, value);
    editing_ = true;
    bool ok = doc_->applyEdit(patch, tr("%1 of %2").arg(key, name),
                              QString::fromStdString(pointer) + "#" + QString::number(gesture));
    editing_ = false;
    if (!ok)
        showMaterial();
}

void MaterialsDock::addTextureFile() {
    const QString relative = pickTextureFile(doc_, this);
    if (relative.isEmpty())
        return;
    std::string name;
    Json patch = addTexturePatch(doc_->scene(), QFileInfo(relative).baseName().toStdString(),
                                 Json{{"file", relative.toStdString()}}, &name);
    if (!currentMaterial().isEmpty())
        patch.push_back(
            {{"op", "add"},
             {"path", "/materials/" + pointerToken(currentMaterial().toStdString()) + "/texture"},
             {"value", name}});
    doc_->applyEdit(patch, tr("Texture %1").arg(QString::fromStdString(name)));
    showMaterial();
}

}  // namespace irt::studio
