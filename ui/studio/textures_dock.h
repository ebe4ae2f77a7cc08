// SPDX-License-Identifier: MIT
//
// TexturesDock: the scene's textures in a list (double-click or F2 renames one, and the
// materials that use it follow), and an editor for the selected one: a checkerboard's two
// colours and scale, or an image texture's file, which can be replaced. Add makes a
// checkerboard or takes an image from the scene's folder; Delete refuses a texture that a
// material still uses. Materials pick their texture in the Materials dock.
#pragma once

#include <QLineEdit>
#include <QListWidget>
#include <QStackedWidget>
#include <QWidget>

#include "edit/scene_edits.h"

namespace irt::studio {

class StudioDocument;
class ColorEdit;
class SliderSpin;

/// Asks for an image file for a texture, starting in the scene's folder. Returns its path
/// relative to that folder, or empty when cancelled or when the file lies outside it (a
/// scene reads textures only from its own folder; a dialog then says so).
QString pickTextureFile(StudioDocument* doc, QWidget* parent);

class TexturesDock : public QWidget {
    Q_OBJECT
public:
    TexturesDock(StudioDocument* doc, QWidget* parent = nullptr);

    QListWidget* list() const { return list_; }
    ColorEdit* checkerColor(int k) const { return colors_[k]; }
    SliderSpin* checkerScale() const { return scale_; }
    QLineEdit* file() const { return file_; }
    /// Selects the texture called `name` in the list.
    void selectTexture(const QString& name);
    QString currentTexture() const;

private:
    void refreshList();
    void showTexture();
    void setChecker(const char* key, const Json& value, int gesture);
    void replaceFile();

    StudioDocument* doc_;
    QListWidget* list_;
    QStackedWidget* editor_;
    QWidget* checkerPage_;
    QWidget* filePage_;
    ColorEdit* colors_[2];
    SliderSpin* scale_;
    QLineEdit* file_;
    bool editing_ = false;
};

}  // namespace irt::studio
