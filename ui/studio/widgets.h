// SPDX-License-Identifier: MIT
//
// Small editors shared by the docks: a vector of three numbers, an RGB colour (a swatch
// that opens QColorDialog plus three numeric fields, so values above 1 stay editable), a
// drop-down list, and a slider coupled to a numeric field. Each reports user edits only (never the
// values set from code) with a gesture number: every value of one slider drag carries the same
// number, so the document can merge the drag into one undo step.
#pragma once

#include <QAbstractButton>
#include <QColor>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QListWidget>
#include <QSlider>
#include <QSpinBox>
#include <QToolButton>
#include <QWidget>
#include <array>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "edit/scene_document.h"
#include "scene/description.h"
#include "scene/load.h"

namespace irt::studio {

class StudioDocument;

/// A fresh gesture number (one per discrete edit or per slider drag).
int nextGesture();
/// While a field of the studio's (NumberField, WholeField) takes an arrow-key, arrow-button
/// or wheel step, the gesture that step belongs to; 0 otherwise. A field's steps less than
/// kStepPauseMs apart are one gesture, so the document makes them one undo step.
int activeStepGesture();
inline constexpr int kStepPauseMs = 600;

/// The steps of one of the studio's number fields: a run of them is one gesture.
class FieldSteps {
public:
    /// Runs `step` (the field's own stepBy) as a step of the current run, or of a new one.
    void step(const std::function<void()>& step);

private:
    int gesture_ = 0;
    qint64 last_ = 0;  ///< ms since the epoch of the last step
};

/// The largest magnitude the studio's number fields take unless told otherwise: the scene
/// format's limit on colours (kMaxColor), which no coordinate or size of a scene nears. A
/// narrower range showed a larger value clamped, and its first step wrote the clamped value.
inline constexpr double kFieldLimit = kMaxColor;

/// A spin box that holds 6 decimals but shows no trailing zeros: 0.7 reads "0.7" and 1 reads
/// "1", where QDoubleSpinBox writes "0.700000" and "1.000000". Its steps are FieldSteps, and
/// the wheel steps it only while it has the focus (otherwise the panel under it scrolls).
class NumberField : public QDoubleSpinBox {
    Q_OBJECT
public:
    explicit NumberField(QWidget* parent = nullptr);
    QString textFromValue(double value) const override;
    void stepBy(int steps) override;
    /// Sized for the values a field shows, not for its range's ends (±kFieldLimit would
    /// widen every field by four digits); a longer value scrolls in the field.
    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void wheelEvent(QWheelEvent* event) override;

private:
    /// `hint` less what the range's ends take over a value like -99999.999999.
    QSize withoutRangeWidth(QSize hint) const;
    FieldSteps steps_;
};

/// A whole-number spin box with NumberField's steps and wheel.
class WholeField : public QSpinBox {
    Q_OBJECT
public:
    explicit WholeField(QWidget* parent = nullptr);
    void stepBy(int steps) override;

protected:
    void wheelEvent(QWheelEvent* event) override;

private:
    FieldSteps steps_;
};

/// A drop-down list that the wheel changes only while it has the focus (otherwise the
/// panel under it scrolls), as NumberField: a panel's lists choose materials, light types
/// and textures, and a scroll of the panel must not.
class ChoiceField : public QComboBox {
    Q_OBJECT
public:
    explicit ChoiceField(QWidget* parent = nullptr);

protected:
    void wheelEvent(QWheelEvent* event) override;
};

/// SliderSpin's slider: the wheel moves it only while it has the focus, and a run of its
/// key and wheel steps is one gesture, as a NumberField's (activeStepGesture()).
class StepSlider : public QSlider {
    Q_OBJECT
public:
    explicit StepSlider(QWidget* parent = nullptr);

    /// While a mouse button is held on the slider, the gesture of that press: a drag of the
    /// handle, or the page steps Qt repeats while the groove is held down; 0 otherwise.
    int heldGesture() const { return held_; }

protected:
    void keyPressEvent(QKeyEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    /// A release the slider never gets (a modal dialog opened under the held button) must
    /// not leave the press held: losing the focus, or going hidden, ends it.
    void focusOutEvent(QFocusEvent* event) override;
    void hideEvent(QHideEvent* event) override;

private:
    void endHeldPress();

    FieldSteps steps_;
    int held_ = 0;
};

/// A numeric field with the studio's defaults: no keyboard tracking, 6 decimals, shown
/// without trailing zeros.
QDoubleSpinBox* makeNumberField(double min, double max, QWidget* parent);
/// A whole-number field in [min, max], likewise without keyboard tracking.
QSpinBox* makeWholeField(int min, int max, QWidget* parent);
/// "(1, 2.5, -3)": a vector as the panels' labels show it, 4 significant digits.
QString vec3Text(const Vec3& v);

/// The layout the list docks share: the list on top (taking the spare height), a row of
/// buttons, then the editor of the selected entry.
void layOutListDock(QWidget* dock, QWidget* list, std::initializer_list<QWidget*> buttons,
                    QWidget* editor);

/// The entries of a list dock's list are names of the scene (materials, textures, views):
/// each item holds its name in Qt::UserRole, which stays the scene's name while the user
/// types over the text.
///
/// Refills `list` with `names` without signals, keeping the current entry (the first
/// when it has gone); the caller then shows the entry now current.
void fillNamedList(QListWidget* list, const std::vector<std::string>& names);
/// The scene name of `list`'s current entry (empty: none).
QString currentName(const QListWidget* list);
/// Makes the entry called `name` current, if `list` has one.
void selectName(QListWidget* list, const QString& name);
/// Lets the user rename `list`'s entries in place (F2, and double-click unless the list uses
/// it otherwise). Once the editor has closed (the edit rebuilds the list and deletes the
/// item), the patch `build(from, to)` is applied as the undoable step "Rename `what` from
/// to to"; the renamed entry stays current, and a refused rename calls `refresh` so that
/// the list shows the scene's name again.
/// Connects a panel's `refresh` to the document: on a new or opened scene, and after an
/// edit that changed one of the top-level sections `sections` of the scene's JSON, which
/// are what the panel shows (a camera move changes none). While `*editing` is set the edit
/// is the panel's own, which its fields show already. The connections keep what the panel
/// last saw of those sections, so that a slider step on a material does not rebuild the
/// lights' list.
void refreshOnChange(QWidget* panel, StudioDocument* doc, std::vector<std::string> sections,
                     const bool* editing, std::function<void()> refresh);
void makeRenameable(QListWidget* list, StudioDocument* doc, const QString& what,
                    std::function<Json(const std::string& from, const std::string& to)> build,
                    std::function<void()> refresh);
/// While `widget` has the focus, `key` clicks `button` (an open item editor keeps the key).
void addKeyFor(QWidget* widget, const QKeySequence& key, QAbstractButton* button);

class Vec3Edit : public QWidget {
    Q_OBJECT
public:
    explicit Vec3Edit(QWidget* parent = nullptr, double min = -kFieldLimit,
                      double max = kFieldLimit);
    Vec3 value() const;
    void setValue(const Vec3& v);

Q_SIGNALS:
    void edited(const irt::Vec3& value, int gesture);

private:
    std::array<QDoubleSpinBox*, 3> fields_{};
    Vec3 value_{0.0};  ///< exact: the fields show it rounded, and clamped to their range
};

class ColorEdit : public QWidget {
    Q_OBJECT
public:
    /// `max`: the largest component the fields take (a fraction such as k_r: 1).
    explicit ColorEdit(QWidget* parent = nullptr, double max = kMaxColor);
    Color value() const { return fields_->value(); }
    void setValue(const Color& c);
    /// The colour the picker offers for `c` (display values, its largest component at most
    /// 1) and the scale that `c`'s brightness above 1 keeps: picked × scale is the new value.
    static QColor pickerColor(const Color& c, double* scale);
    /// The linear colour that `picked` in the picker means, `scale` times as bright.
    static Color fromPicker(const QColor& picked, double scale);
    /// Closes every colour dialog open below `root`, changing nothing more: once another
    /// scene replaced the document (a reload), the dialog's colours, and its Cancel's
    /// colour to put back, would land on whatever material or light the panel shows now.
    static void abandonDialogs(QWidget* root);

Q_SIGNALS:
    void edited(const irt::Color& value, int gesture);

private:
    void pick();
    void updateSwatch();

    QToolButton* swatch_;
    Vec3Edit* fields_;
};

class SliderSpin : public QWidget {
    Q_OBJECT
public:
    SliderSpin(double min, double max, QWidget* parent = nullptr);
    /// Lets the field take values beyond the slider's range (the slider then stays at
    /// its end): the scene format allows more than the slider shows.
    void setFieldRange(double min, double max) { field_->setRange(min, max); }
    double value() const { return field_->value(); }
    void setValue(double v);
    QSlider* slider() const { return slider_; }
    QDoubleSpinBox* field() const { return field_; }

Q_SIGNALS:
    void edited(double value, int gesture);

private:
    int toSlider(double v) const;
    double fromSlider(int s) const;

    StepSlider* slider_;
    QDoubleSpinBox* field_;
    double min_, max_;
    int gesture_ = 0;
    bool setting_ = false;
};

}  // namespace irt::studio
