// SPDX-License-Identifier: MIT
#include "studio/textures_dock.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalBlocker>

#include "studio/document.h"
#include "studio/widgets.h"

namespace irt::studio {

QString pickTextureFile(StudioDocument* doc, QWidget* parent) {
    const QString folder = doc->textureFolder();
    QString file =
        QFileDialog::getOpenFileName(parent, QObject::tr("Texture image"), folder,
                                     QObject::tr("Images (*.png *.jpg *.jpeg *.exr *.tif *.tiff)"));
    if (file.isEmpty())
        return {};
    // Texture paths are relative to the scene's folder, which they may not leave: say so
    // where the user is looking, not only in the status bar.
    QString relative = QDir(folder).relativeFilePath(file);
    if (relative.startsWith(QLatin1String("..")) || QDir::isAbsolutePath(relative)) {
        const QString text =
            QObject::tr(
                "%1 lies outside the scene's folder %2. A scene reads textures only "
                "from its own folder and the folders below it: copy the image there "
                "first.")
                .arg(file, folder);
        Q_EMIT doc->errorOccurred(text);
        auto* box =
            new QMessageBox(QMessageBox::Warning, QObject::tr("Texture outside the scene's folder"),
                            text, QMessageBox::Ok, parent);
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->setObjectName("errorBox");
        box->open();
        return {};
    }
    return relative;
}

TexturesDock::TexturesDock(StudioDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    list_ = new QListWidget(this);
    auto* addChecker = new QPushButton(tr("Add checker"), this);
    addChecker->setObjectName("addChecker");
    auto* addImage = new QPushButton(tr("Add image…"), this);
    addImage->setObjectName("addImage");
    auto* remove = new QPushButton(tr("Delete"), this);
    remove->setObjectName("deleteTexture");
    remove->setToolTip(tr("Delete the selected texture (Del; refused while a material uses it)"));

    editor_ = new QStackedWidget(this);
    checkerPage_ = new QWidget(editor_);
    auto* checkerForm = new QFormLayout(checkerPage_);
    colors_[0] = new ColorEdit(checkerPage_);
    colors_[1] = new ColorEdit(checkerPage_);
    scale_ = new SliderSpin(0.5, 64.0, checkerPage_);
    scale_->setFieldRange(1e-6, 1e6);
    checkerForm->addRow(tr("Colour 1"), colors_[0]);
    checkerForm->addRow(tr("Colour 2"), colors_[1]);
    checkerForm->addRow(tr("Checks per unit"), scale_);
    filePage_ = new QWidget(editor_);
    auto* fileForm = new QFormLayout(filePage_);
    file_ = new QLineEdit(filePage_);
    file_->setReadOnly(true);
    auto* replace = new QPushButton(tr("Replace…"), filePage_);
    replace->setObjectName("replaceImage");
    auto* fileRow = new QHBoxLayout;
    fileRow->addWidget(file_, 1);
    fileRow->addWidget(replace);
    fileForm->addRow(tr("Image"), fileRow);
    editor_->addWidget(checkerPage_);
    editor_->addWidget(filePage_);

    layOutListDock(this, list_, {addChecker, addImage, remove}, editor_);
    addKeyFor(list_, QKeySequence::Delete, remove);

    auto colorsJson = [this] {
        return Json::array({vec3Json(colors_[0]->value()), vec3Json(colors_[1]->value())});
    };
    for (ColorEdit* c : colors_)
        connect(c, &ColorEdit::edited, this, [this, colorsJson](const Color&, int gesture) {
            setChecker("colors", colorsJson(), gesture);
        });
    connect(scale_, &SliderSpin::edited, this,
            [this](double v, int gesture) { setChecker("scale", v, gesture); });
    connect(replace, &QPushButton::clicked, this, &TexturesDock::replaceFile);

    auto add = [this](const std::string& base, const Json& texture, const QString& label) {
        std::string name;
        const Json patch = addTexturePatch(doc_->scene(), base, texture, &name);
        if (doc_->applyEdit(patch, label.arg(QString::fromStdString(name))))
            selectTexture(QString::fromStdString(name));
    };
    connect(addChecker, &QPushButton::clicked, this, [add] {
        add("checker", Json{{"checker", Json::object()}}, tr("Add texture %1"));
    });
    connect(addImage, &QPushButton::clicked, this, [this, add] {
        const QString relative = pickTextureFile(doc_, this);
        if (!relative.isEmpty())
            add(QFileInfo(relative).baseName().toStdString(),
                Json{{"file", relative.toStdString()}}, tr("Add texture %1"));
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        const QString t = currentTexture();
        if (!t.isEmpty())
            doc_->applyEdit([&] { return deleteTexturePatch(doc_->scene(), t.toStdString()); },
                            tr("Delete texture %1").arg(t));
    });
    // The materials that use the texture follow its new name.
    makeRenameable(
        list_, doc_, tr("texture"),
        [this](const std::string& from, const std::string& to) {
            return renameTexturePatch(doc_->scene(), from, to);
        },
        [this] { refreshList(); });
    connect(list_, &QListWidget::currentRowChanged, this, &TexturesDock::showTexture);
    refreshOnChange(this, doc_, {"textures"}, &editing_, [this] { refreshList(); });
    refreshList();
}

QString TexturesDock::currentTexture() const {
    return currentName(list_);
}

void TexturesDock::selectTexture(const QString& name) {
    selectName(list_, name);
}

void TexturesDock::refreshList() {
    std::vector<std::string> names;
    for (const auto& [name, _] : doc_->description().textures) names.push_back(name);
    fillNamedList(list_, names);
    showTexture();
}

void TexturesDock::showTexture() {
    auto it = doc_->description().textures.find(currentTexture().toStdString());
    editor_->setEnabled(it != doc_->description().textures.end());
    if (!editor_->isEnabled()) {  // no texture: an empty editor, not the last one's values
        const TextureDesc none;
        colors_[0]->setValue(none.checkerColors[0]);
        colors_[1]->setValue(none.checkerColors[1]);
        scale_->setValue(none.checkerScale);
        file_->clear();
        editor_->setCurrentWidget(checkerPage_);
        return;
    }
    const TextureDesc& t = it->second;
    if (t.kind == TextureDesc::Kind::Checker) {
        editor_->setCurrentWidget(checkerPage_);
        colors_[0]->setValue(t.checkerColors[0]);
        colors_[1]->setValue(t.checkerColors[1]);
        scale_->setValue(t.checkerScale);
    } else {
        editor_->setCurrentWidget(filePage_);
        file_->setText(QString::fromStdString(t.file));
    }
}

void TexturesDock::setChecker(const char* key, const Json& value, int gesture) {
    const QString name = currentTexture();
    if (name.isEmpty())
        return;
    const std::string pointer = "/textures/" + pointerToken(name.toStdString()) + "/checker/" + key;
    editing_ = true;
    const bool ok = doc_->applyEdit(
        setValuePatch(doc_->json(), pointer, value), tr("%1 of texture %2").arg(key, name),
        QString::fromStdString(pointer) + "#" + QString::number(gesture));
    editing_ = false;
    if (!ok)
        showTexture();
}

void TexturesDock::replaceFile() {
    const QString name = currentTexture();
    if (name.isEmpty())
        return;
    const QString relative = pickTextureFile(doc_, this);
    if (relative.isEmpty())
        return;
    doc_->applyEdit(
        setValuePatch(doc_->json(), "/textures/" + pointerToken(name.toStdString()) + "/file",
                      relative.toStdString()),
        tr("Image of texture %1").arg(name));
    showTexture();
}

}  // namespace irt::studio
