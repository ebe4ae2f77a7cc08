// SPDX-License-Identifier: MIT
//
// MaterialsDock: the scene's materials in a list, and an editor for the selected one's
// Ward parameters (SPEC 1): colour pickers with numeric fields for ρ_d, ρ_s, k_r and k_t,
// sliders with fields for σ and η, and a texture picker that can add an image file from
// the scene's folder. A slider drag is one undo step.
#pragma once

#include <QComboBox>
#include <QListWidget>
#include <QWidget>

#include "edit/scene_edits.h"

namespace irt::studio {

class StudioDocument;
class ColorEdit;
class SliderSpin;

class MaterialsDock : public QWidget {
    Q_OBJECT
public:
    MaterialsDock(StudioDocument* doc, QWidget* parent = nullptr);

    QListWidget* list() const { return list_; }
    ColorEdit* diffuse() const { return diffuse_; }
    SliderSpin* roughness() const { return roughness_; }
    QComboBox* texture() const { return texture_; }
    /// Selects the material called `name` in the list.
    void selectMaterial(const QString& name);
    QString currentMaterial() const;

private:
    void refreshList();
    void showMaterial();
    void setKey(const char* key, const Json& value, int gesture);
    void addTextureFile();

    StudioDocument* doc_;
    QListWidget* list_;
    QWidget* editor_;
    ColorEdit *diffuse_, *specular_, *reflect_, *transmit_;
    SliderSpin *roughness_, *ior_;
    QComboBox* texture_;
    bool editing_ = false;
};

}  // namespace irt::studio
