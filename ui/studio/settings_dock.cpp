// SPDX-License-Identifier: MIT
#include "studio/settings_dock.h"

#include <QFormLayout>
#include <QGroupBox>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "scene/load.h"
#include "studio/document.h"
#include "studio/widgets.h"

namespace irt::studio {

SettingsDock::SettingsDock(StudioDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* camera = new QGroupBox(tr("Camera"), this);
    auto* cameraForm = new QFormLayout(camera);
    eye_ = new Vec3Edit(camera);
    target_ = new Vec3Edit(camera);
    up_ = new Vec3Edit(camera);
    // The scene format takes 0 < fov < 180; the field's ends are the nearest it can show.
    fov_ = makeNumberField(0.001, 179.999, camera);
    fov_->setSingleStep(1.0);
    fov_->setSuffix(QStringLiteral("°"));
    cameraForm->addRow(tr("Eye"), eye_);
    cameraForm->addRow(tr("Target"), target_);
    cameraForm->addRow(tr("Up"), up_);
    cameraForm->addRow(tr("Field of view"), fov_);
    fov_->setToolTip(tr("Vertical field of view, in degrees"));

    auto* render = new QGroupBox(tr("Rendering"), this);
    auto* renderForm = new QFormLayout(render);
    width_ = makeWholeField(1, kMaxImageSize, render);
    height_ = makeWholeField(1, kMaxImageSize, render);
    width_->setToolTip(
        tr("What irt render and Render Image start from; the viewport renders "
           "at its own size"));
    height_->setToolTip(width_->toolTip());
    epsilon_ = makeNumberField(kMinEpsilon, kMaxEpsilon, render);
    epsilon_->setSingleStep(0.01);
    epsilon_->setToolTip(
        tr("The error bound irt render and Render Image start from; the "
           "viewport renders at the ε of the Preferences"));
    maxDepth_ = makeWholeField(0, kMaxTraceDepth, render);
    maxDepth_->setToolTip(tr("Reflection and refraction bounces below the eye ray"));
    background_ = new ColorEdit(render);
    background_->setToolTip(tr("Radiance of rays that hit nothing"));
    ambient_ = new ColorEdit(render);
    ambient_->setToolTip(tr("k_a: the ambient term is k_a times the diffuse colour"));
    renderForm->addRow(tr("Width"), width_);
    renderForm->addRow(tr("Height"), height_);
    renderForm->addRow(tr("ε"), epsilon_);
    renderForm->addRow(tr("Trace depth"), maxDepth_);
    renderForm->addRow(tr("Background"), background_);
    renderForm->addRow(tr("Ambient"), ambient_);

    auto* layout = new QVBoxLayout(this);
    layout->addWidget(camera);
    layout->addWidget(render);
    layout->addStretch(1);

    const struct {
        Vec3Edit* field;
        const char* key;
        QString label;
    } vectors[] = {{eye_, "eye", tr("Camera eye")},
                   {target_, "target", tr("Camera target")},
                   {up_, "up", tr("Camera up")}};
    for (const auto& v : vectors)
        connect(v.field, &Vec3Edit::edited, this,
                [this, key = std::string(v.key), label = v.label](const Vec3& value, int) {
                    edit("/camera/" + key, vec3Json(value), label);
                });
    connect(fov_, &QDoubleSpinBox::valueChanged, this,
            [this](double v) { edit("/camera/fov_y_deg", v, tr("Field of view")); });
    connect(width_, &QSpinBox::valueChanged, this,
            [this](int v) { edit("/settings/width", v, tr("Image width")); });
    connect(height_, &QSpinBox::valueChanged, this,
            [this](int v) { edit("/settings/height", v, tr("Image height")); });
    connect(epsilon_, &QDoubleSpinBox::valueChanged, this,
            [this](double v) { edit("/settings/epsilon", v, tr("Scene ε")); });
    connect(maxDepth_, &QSpinBox::valueChanged, this,
            [this](int v) { edit("/settings/max_depth", v, tr("Trace depth")); });
    // A drag in the colour dialog is one undo step.
    connect(background_, &ColorEdit::edited, this, [this](const Color& c, int gesture) {
        edit("/settings/background", vec3Json(c), tr("Background"),
             QString("settings/background#%1").arg(gesture));
    });
    connect(ambient_, &ColorEdit::edited, this, [this](const Color& c, int gesture) {
        edit("/settings/ambient", vec3Json(c), tr("Ambient"),
             QString("settings/ambient#%1").arg(gesture));
    });
    refreshOnChange(this, doc_, {"settings"}, &editing_, [this] { refresh(); });
    // The camera moves in the viewport too, as edits of the camera alone (which
    // refreshOnChange leaves to the viewport): each shows here.
    connect(doc_, &StudioDocument::changed, this, [this](bool cameraOnly) {
        if (cameraOnly && !editing_)
            showCamera();
    });
    refresh();
}

void SettingsDock::edit(const std::string& pointer, const Json& value, const QString& label,
                        const QString& mergeKey) {
    editing_ = true;
    const bool ok = doc_->applyEdit(setValuePatch(doc_->json(), pointer, value), label, mergeKey);
    editing_ = false;
    if (!ok)
        refresh();  // refused (the document said why): show what the scene holds
}

void SettingsDock::refresh() {
    showCamera();
    const SceneDescription& scene = doc_->description();
    background_->setValue(scene.settings.background);
    ambient_->setValue(scene.settings.ambient);
    QSignalBlocker b1(width_), b2(height_), b3(epsilon_), b4(maxDepth_);
    width_->setValue(scene.settings.width);
    height_->setValue(scene.settings.height);
    epsilon_->setValue(scene.settings.epsilon);
    maxDepth_->setValue(scene.settings.maxDepth);
}

void SettingsDock::showCamera() {
    const CameraDesc& camera = doc_->description().camera;
    eye_->setValue(camera.eye);
    target_->setValue(camera.target);
    up_->setValue(camera.up);
    QSignalBlocker block(fov_);
    fov_->setValue(camera.fovYDeg);
}

}  // namespace irt::studio
