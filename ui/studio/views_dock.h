// SPDX-License-Identifier: MIT
//
// ViewsDock: the scene's saved views (cameras with names, which notes can show). Go to
// (double-click or Enter) flies the viewport there; Save current camera adds one; Update
// sets the selected one to the current camera; Delete removes it, and the notes that
// showed it keep their text; F2 renames it, and those notes follow.
#pragma once

#include <QLabel>
#include <QListWidget>
#include <QWidget>

#include "scene/description.h"

namespace irt::studio {

class StudioDocument;

class ViewsDock : public QWidget {
    Q_OBJECT
public:
    ViewsDock(StudioDocument* doc, QWidget* parent = nullptr);

    QListWidget* list() const { return list_; }
    void selectView(const QString& name);
    QString currentView() const;
    /// Adds a view of the scene's camera, named view, view_2, ...; false if refused.
    bool saveCurrentCamera();

Q_SIGNALS:
    /// The user asked to look through a saved view.
    void viewChosen(const irt::CameraDesc& camera);

private:
    void refreshList();
    void showView();
    std::optional<size_t> currentIndex() const;

    StudioDocument* doc_;
    QListWidget* list_;
    QLabel* camera_;
};

}  // namespace irt::studio
