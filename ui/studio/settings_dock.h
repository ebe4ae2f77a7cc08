// SPDX-License-Identifier: MIT
//
// SettingsDock: the scene's camera (eye, target, up and vertical field of view) and its
// render settings (image size, ε, trace depth, background and ambient), each field an
// undoable edit of the scene. The image size and ε are what `irt render` and Render Image
// start from; the viewport renders at its own size and at the ε of the Preferences.
#pragma once

#include <QDoubleSpinBox>
#include <QSpinBox>
#include <QWidget>

#include "edit/scene_edits.h"

namespace irt::studio {

class StudioDocument;
class ColorEdit;
class Vec3Edit;

class SettingsDock : public QWidget {
    Q_OBJECT
public:
    SettingsDock(StudioDocument* doc, QWidget* parent = nullptr);

    Vec3Edit* eye() const { return eye_; }
    Vec3Edit* target() const { return target_; }
    Vec3Edit* up() const { return up_; }
    QDoubleSpinBox* fov() const { return fov_; }
    QSpinBox* width() const { return width_; }
    QSpinBox* height() const { return height_; }
    QDoubleSpinBox* epsilon() const { return epsilon_; }
    QSpinBox* maxDepth() const { return maxDepth_; }
    ColorEdit* background() const { return background_; }
    ColorEdit* ambient() const { return ambient_; }

private:
    /// Shows the scene's values (after any edit of the camera or the settings, and after a
    /// refused edit, so that a refused value does not stay). A field shows its value rounded
    /// to its decimals, and one beyond its range (an ε under 1e-6, which the scene format
    /// allows) at its end; the scene keeps the exact value until the field is edited.
    void refresh();
    void showCamera();
    void edit(const std::string& pointer, const Json& value, const QString& label,
              const QString& mergeKey = {});

    StudioDocument* doc_;
    Vec3Edit *eye_, *target_, *up_;
    QDoubleSpinBox *fov_, *epsilon_;
    QSpinBox *width_, *height_, *maxDepth_;
    ColorEdit *background_, *ambient_;
    bool editing_ = false;
};

}  // namespace irt::studio
