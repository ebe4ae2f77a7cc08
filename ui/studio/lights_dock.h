// SPDX-License-Identifier: MIT
//
// LightsDock: the scene's lights in a list, and an editor for the selected one: name,
// type (point or directional), position or direction, colour and falloff. Changing the
// type rewrites the light with the keys that type takes.
#pragma once

#include <QComboBox>
#include <QLineEdit>
#include <QListWidget>
#include <QWidget>

#include "edit/scene_edits.h"

namespace irt::studio {

class StudioDocument;
class ColorEdit;
class Vec3Edit;

class LightsDock : public QWidget {
    Q_OBJECT
public:
    LightsDock(StudioDocument* doc, QWidget* parent = nullptr);

    QListWidget* list() const { return list_; }
    ColorEdit* color() const { return color_; }
    Vec3Edit* position() const { return position_; }
    QComboBox* type() const { return type_; }

private:
    void refreshList();
    void showLight();
    void edit(const Json& patch, const QString& label, const QString& mergeKey = {});
    std::string pointer() const;

    StudioDocument* doc_;
    QListWidget* list_;
    QWidget* editor_;
    QLineEdit* name_;
    QComboBox *type_, *falloff_;
    Vec3Edit* position_;
    ColorEdit* color_;
    bool editing_ = false;
};

}  // namespace irt::studio
