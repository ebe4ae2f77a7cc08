// SPDX-License-Identifier: MIT
#include "studio/widgets.h"

#include <QAction>
#include <QColorDialog>
#include <QDateTime>
#include <QFontMetrics>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPointer>
#include <QSet>
#include <QSignalBlocker>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "image/image.h"
#include "studio/document.h"

namespace irt::studio {

int nextGesture() {
    static int counter = 0;
    return ++counter;
}

namespace {
int activeStep = 0;  // the GUI thread's: fields step there only
}  // namespace

int activeStepGesture() {
    return activeStep;
}

void FieldSteps::step(const std::function<void()>& step) {
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    if (gesture_ == 0 || now - last_ > kStepPauseMs || now < last_)
        gesture_ = nextGesture();
    last_ = now;
    struct Restore {
        int outer;
        ~Restore() { activeStep = outer; }
    } restore{std::exchange(activeStep, gesture_)};
    step();
}

NumberField::NumberField(QWidget* parent) : QDoubleSpinBox(parent) {
    setFocusPolicy(Qt::StrongFocus);  // the wheel neither focuses nor steps it unasked
}

void NumberField::stepBy(int steps) {
    steps_.step([&] { QDoubleSpinBox::stepBy(steps); });
}

void NumberField::wheelEvent(QWheelEvent* event) {
    if (hasFocus())  // else the event goes on to the panel, which scrolls
        QDoubleSpinBox::wheelEvent(event);
    else
        event->ignore();
}

WholeField::WholeField(QWidget* parent) : QSpinBox(parent) {
    setFocusPolicy(Qt::StrongFocus);
}

void WholeField::stepBy(int steps) {
    steps_.step([&] { QSpinBox::stepBy(steps); });
}

void WholeField::wheelEvent(QWheelEvent* event) {
    if (hasFocus())  // else the event goes on to the panel, which scrolls
        QSpinBox::wheelEvent(event);
    else
        event->ignore();
}

ChoiceField::ChoiceField(QWidget* parent) : QComboBox(parent) {
    setFocusPolicy(Qt::StrongFocus);
}

void ChoiceField::wheelEvent(QWheelEvent* event) {
    if (hasFocus())  // else the event goes on to the panel, which scrolls
        QComboBox::wheelEvent(event);
    else
        event->ignore();
}

StepSlider::StepSlider(QWidget* parent) : QSlider(Qt::Horizontal, parent) {
    setFocusPolicy(Qt::StrongFocus);
}

void StepSlider::keyPressEvent(QKeyEvent* event) {
    steps_.step([&] { QSlider::keyPressEvent(event); });
}

void StepSlider::mousePressEvent(QMouseEvent* event) {
    if (held_ == 0)
        held_ = nextGesture();
    QSlider::mousePressEvent(event);
}

void StepSlider::mouseReleaseEvent(QMouseEvent* event) {
    QSlider::mouseReleaseEvent(event);
    if (event->buttons() == Qt::NoButton)
        held_ = 0;
}

void StepSlider::focusOutEvent(QFocusEvent* event) {
    endHeldPress();
    QSlider::focusOutEvent(event);
}

void StepSlider::hideEvent(QHideEvent* event) {
    endHeldPress();
    QSlider::hideEvent(event);
}

void StepSlider::endHeldPress() {
    held_ = 0;
    setRepeatAction(SliderNoAction);  // Qt's page steps would go on until a release
}

void StepSlider::wheelEvent(QWheelEvent* event) {
    if (hasFocus())
        steps_.step([&] { QSlider::wheelEvent(event); });
    else
        event->ignore();  // the panel under it scrolls
}

void layOutListDock(QWidget* dock, QWidget* list, std::initializer_list<QWidget*> buttons,
                    QWidget* editor) {
    auto* row = new QHBoxLayout;
    for (QWidget* b : buttons) row->addWidget(b);
    row->addStretch(1);
    auto* layout = new QVBoxLayout(dock);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(list, 1);
    layout->addLayout(row);
    layout->addWidget(editor);
}

void fillNamedList(QListWidget* list, const std::vector<std::string>& names) {
    const QString keep = currentName(list);
    QSet<QString> before;
    for (int r = 0; r < list->count(); ++r)
        before.insert(list->item(r)->data(Qt::UserRole).toString());
    // Where the current entry is gone, a rename (its undo included: one name gone, one
    // new) takes the selection along, and a delete leaves it on the same row, the entry
    // that followed.
    int row = -1;
    int renamed = -1, added = 0;
    QSignalBlocker block(list);
    const int oldRow = list->currentRow();
    list->clear();
    for (const std::string& n : names) {
        auto* item = new QListWidgetItem(QString::fromStdString(n), list);
        item->setData(Qt::UserRole, item->text());
        item->setFlags(item->flags() | Qt::ItemIsEditable);
        if (item->text() == keep)
            row = list->row(item);
        if (!before.contains(item->text())) {
            renamed = list->row(item);
            ++added;
        }
    }
    if (row < 0 && !keep.isEmpty() && added == 1 && list->count() == before.size())
        row = renamed;
    else if (row < 0 && !keep.isEmpty() && added == 0 && list->count() == before.size() - 1)
        row = list->count() > 0 ? std::clamp(oldRow, 0, list->count() - 1) : -1;  // the last gone
    else if (row < 0 && !names.empty())
        row = 0;  // a list of other names (another scene): its first
    list->setCurrentRow(row);
}

QString currentName(const QListWidget* list) {
    return list->currentItem() ? list->currentItem()->data(Qt::UserRole).toString() : QString();
}

void selectName(QListWidget* list, const QString& name) {
    for (int row = 0; row < list->count(); ++row)
        if (list->item(row)->data(Qt::UserRole).toString() == name) {
            list->setCurrentRow(row);
            return;
        }
}

void refreshOnChange(QWidget* panel, StudioDocument* doc, std::vector<std::string> sections,
                     const bool* editing, std::function<void()> refresh) {
    const auto shown = [doc, sections = std::move(sections)] {
        Json out = Json::object();
        for (const std::string& s : sections)
            if (doc->json().contains(s))
                out[s] = doc->json()[s];
        return out;
    };
    auto seen = std::make_shared<Json>(shown());
    QObject::connect(doc, &StudioDocument::reset, panel, [seen, shown, refresh] {
        *seen = shown();
        refresh();
    });
    QObject::connect(doc, &StudioDocument::changed, panel,
                     [seen, shown, editing, refresh](bool cameraOnly) {
                         if (cameraOnly)
                             return;
                         Json now = shown();
                         const bool changed = now != *seen;
                         *seen = std::move(now);
                         if (changed && !(editing && *editing))
                             refresh();
                     });
}

void makeRenameable(QListWidget* list, StudioDocument* doc, const QString& what,
                    std::function<Json(const std::string& from, const std::string& to)> build,
                    std::function<void()> refresh) {
    auto rename = [list, doc, what, build = std::move(build), refresh = std::move(refresh)](
                      const QString& from, const QString& to) {
        if (doc->applyEdit([&] { return build(from.toStdString(), to.toStdString()); },
                           QObject::tr("Rename %1 %2 to %3").arg(what, from, to)))
            selectName(list, to);
        else
            refresh();  // the item shows the scene's name again
    };
    QObject::connect(list, &QListWidget::itemChanged, list,
                     [list, rename = std::move(rename)](QListWidgetItem* item) {
                         const QString from = item->data(Qt::UserRole).toString();
                         const QString to = item->text().trimmed();
                         if (to == from) {  // only spaces added: the name stays as it was
                             QSignalBlocker block(list);
                             item->setText(from);
                             return;
                         }
                         QMetaObject::invokeMethod(
                             list, [rename, from, to] { rename(from, to); }, Qt::QueuedConnection);
                     });
}

void addKeyFor(QWidget* widget, const QKeySequence& key, QAbstractButton* button) {
    auto* action = new QAction(widget);
    action->setShortcut(key);
    action->setShortcutContext(Qt::WidgetShortcut);
    QObject::connect(action, &QAction::triggered, button, &QAbstractButton::click);
    widget->addAction(action);
    if (button->toolTip().isEmpty())
        button->setToolTip(
            QObject::tr("%1 (%2)").arg(button->text(), key.toString(QKeySequence::NativeText)));
}

QString NumberField::textFromValue(double value) const {
    QString text = QDoubleSpinBox::textFromValue(value);
    const QString point = locale().decimalPoint();
    if (!text.contains(point))
        return text;
    while (text.endsWith(QLatin1Char('0'))) text.chop(1);
    if (text.endsWith(point))
        text.chop(point.size());
    return text == QLatin1String("-0") ? QStringLiteral("0") : text;
}

QSize NumberField::withoutRangeWidth(QSize hint) const {
    // QAbstractSpinBox sizes the text for the longer of its range's ends, cut at 18
    // characters.
    const QFontMetrics metrics(font());
    const auto width = [&](double v) {
        return metrics.horizontalAdvance(textFromValue(v).left(18) + QLatin1Char(' '));
    };
    const int range = std::max(width(minimum()), width(maximum()));
    const int typical = width(-99999.999999);
    if (range > typical)
        hint.rwidth() -= range - typical;
    return hint;
}

QSize NumberField::sizeHint() const {
    return withoutRangeWidth(QDoubleSpinBox::sizeHint());
}

QSize NumberField::minimumSizeHint() const {
    return withoutRangeWidth(QDoubleSpinBox::minimumSizeHint());
}

QDoubleSpinBox* makeNumberField(double min, double max, QWidget* parent) {
    auto* field = new NumberField(parent);
    field->setRange(min, max);
    field->setDecimals(6);
    field->setSingleStep(0.05);
    field->setKeyboardTracking(false);
    field->setMinimumWidth(70);
    return field;
}

QSpinBox* makeWholeField(int min, int max, QWidget* parent) {
    auto* field = new WholeField(parent);
    field->setRange(min, max);
    field->setKeyboardTracking(false);
    return field;
}

QString vec3Text(const Vec3& v) {
    return QStringLiteral("(%1, %2, %3)")
        .arg(v.x, 0, 'g', 4)
        .arg(v.y, 0, 'g', 4)
        .arg(v.z, 0, 'g', 4);
}

Vec3Edit::Vec3Edit(QWidget* parent, double min, double max) : QWidget(parent) {
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    for (int i = 0; i < 3; ++i) {
        QDoubleSpinBox*& field = fields_[size_t(i)];
        field = makeNumberField(min, max, this);
        layout->addWidget(field);
        // Only the component typed into changes: the others keep their exact values, which
        // a field may show rounded to its decimals or clamped to its range.
        connect(field, &QDoubleSpinBox::valueChanged, this, [this, i](double v) {
            value_[i] = v;
            const int step = activeStepGesture();
            Q_EMIT edited(value_, step ? step : nextGesture());
        });
    }
}

Vec3 Vec3Edit::value() const {
    return value_;
}

void Vec3Edit::setValue(const Vec3& v) {
    value_ = v;
    for (int i = 0; i < 3; ++i) {
        QSignalBlocker block(fields_[i]);
        fields_[i]->setValue(v[i]);
    }
}

ColorEdit::ColorEdit(QWidget* parent, double max) : QWidget(parent) {
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    swatch_ = new QToolButton(this);
    swatch_->setToolTip(tr("Pick a colour"));
    swatch_->setFixedWidth(32);
    fields_ = new Vec3Edit(this, 0.0, max);
    layout->addWidget(swatch_);
    layout->addWidget(fields_, 1);
    connect(swatch_, &QToolButton::clicked, this, &ColorEdit::pick);
    connect(fields_, &Vec3Edit::edited, this, [this](const Vec3& v, int gesture) {
        updateSwatch();
        Q_EMIT edited(v, gesture);
    });
    updateSwatch();
}

void ColorEdit::setValue(const Color& c) {
    fields_->setValue(c);
    updateSwatch();
}

void ColorEdit::updateSwatch() {
    Color c = value();
    QColor shown(encodeSrgb8(float(c.x)), encodeSrgb8(float(c.y)), encodeSrgb8(float(c.z)));
    swatch_->setStyleSheet(QString("background-color: %1;").arg(shown.name()));
}

namespace {

double srgbFromLinear(double v) {
    v = std::clamp(v, 0.0, 1.0);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

double linearFromSrgb(double s) {
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

}  // namespace

namespace {
/// The property abandonDialogs sets on a colour dialog it closes.
constexpr char kAbandoned[] = "irtAbandoned";
}  // namespace

void ColorEdit::abandonDialogs(QWidget* root) {
    for (QColorDialog* dialog : root->findChildren<QColorDialog*>(QStringLiteral("colourDialog")))
        if (dialog->isVisible()) {
            dialog->setProperty(kAbandoned, true);
            dialog->reject();
        }
}

QColor ColorEdit::pickerColor(const Color& c, double* scale) {
    // The dialog works in display (sRGB) values of at most 1; the scene holds linear ones,
    // and a light's may be far above 1. The dialog picks the hue and shade, the scale keeps
    // the brightness.
    // Its values are 8-bit, so the colour offered is too, and compares equal to what an
    // unchanged dialog gives back.
    *scale = std::max({1.0, c.x, c.y, c.z});
    auto display = [&](double v) { return int(std::lround(255.0 * srgbFromLinear(v / *scale))); };
    return QColor(display(c.x), display(c.y), display(c.z));
}

Color ColorEdit::fromPicker(const QColor& picked, double scale) {
    return Color(linearFromSrgb(picked.redF()), linearFromSrgb(picked.greenF()),
                 linearFromSrgb(picked.blueF())) *
           scale;
}

void ColorEdit::pick() {
    const Color before = value();
    double scale = 1.0;
    const QColor initial = pickerColor(before, &scale);
    // Each colour the dialog shows is applied at once (one undo step for the whole dialog);
    // Cancel puts the colour back, and the colour it opened with changes nothing.
    const int gesture = nextGesture();
    auto show = [this, before, initial, scale, gesture](const QColor& c) {
        if (!c.isValid())
            return;
        const Color next = c.rgb() == initial.rgb() ? before : fromPicker(c, scale);
        if (next == value())
            return;
        setValue(next);
        Q_EMIT edited(next, gesture);
    };
    // On the heap: should the panel go while the dialog is open, the dialog goes with it.
    QPointer<QColorDialog> dialog = new QColorDialog(initial, this);
    dialog->setObjectName("colourDialog");
    dialog->setWindowTitle(tr("Colour"));
    // Qt's own dialog reports every colour shown (currentColorChanged); a native one
    // may report only the last.
    dialog->setOption(QColorDialog::DontUseNativeDialog);
    connect(dialog, &QColorDialog::currentColorChanged, this, show);
    const int result = dialog->exec();
    if (!dialog)
        return;  // this editor was deleted with it
    const QColor chosen = dialog->selectedColor();
    const bool abandoned = dialog->property(kAbandoned).toBool();
    delete dialog;
    if (abandoned)
        return;
    show(result == QDialog::Accepted ? chosen : initial);
}

SliderSpin::SliderSpin(double min, double max, QWidget* parent)
    : QWidget(parent), min_(min), max_(max) {
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    slider_ = new StepSlider(this);
    slider_->setRange(0, 1000);
    field_ = makeNumberField(min, max, this);
    field_->setSingleStep((max - min) / 100.0);
    layout->addWidget(slider_, 1);
    layout->addWidget(field_);
    connect(slider_, &QSlider::sliderPressed, this, [this] { gesture_ = nextGesture(); });
    connect(slider_, &QSlider::valueChanged, this, [this](int s) {
        if (setting_)
            return;
        double v = fromSlider(s);
        {
            QSignalBlocker block(field_);
            field_->setValue(v);
        }
        // A drag keeps one gesture, and so do the page steps of one press on the groove (Qt
        // repeats them while it is held) and a run of key or wheel steps.
        const int step = activeStepGesture();
        const int held = slider_->heldGesture();
        Q_EMIT edited(v, slider_->isSliderDown() ? gesture_
                         : held                  ? held
                         : step                  ? step
                                                 : nextGesture());
    });
    connect(field_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (setting_)
            return;
        setting_ = true;
        slider_->setValue(toSlider(v));
        setting_ = false;
        const int step = activeStepGesture();
        Q_EMIT edited(v, step ? step : nextGesture());
    });
}

void SliderSpin::setValue(double v) {
    setting_ = true;
    {
        QSignalBlocker block(field_);
        field_->setValue(v);
    }
    slider_->setValue(toSlider(v));
    setting_ = false;
}

int SliderSpin::toSlider(double v) const {
    return int(std::lround(std::clamp((v - min_) / (max_ - min_), 0.0, 1.0) * 1000.0));
}

double SliderSpin::fromSlider(int s) const {
    return min_ + (max_ - min_) * s / 1000.0;
}

}  // namespace irt::studio
