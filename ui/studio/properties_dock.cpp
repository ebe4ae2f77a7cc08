// SPDX-License-Identifier: MIT
#include "studio/properties_dock.h"

#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPointer>
#include <QScrollArea>
#include <QVBoxLayout>

#include "studio/document.h"
#include "studio/widgets.h"
#include "util/error.h"

namespace irt::studio {

namespace {

bool isVec3(const Json& v) {
    return v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() &&
           v[2].is_number();
}

/// The object's parameters with the optional ones the canonical JSON leaves out at their
/// default (docs/scene-format.md): a cone's top_radius, 0 for a pointed cone.
Json withOptionalKeys(const Json& object) {
    Json all = object;
    if (all.value("type", "") == "cone" && !all.contains("top_radius"))
        all["top_radius"] = 0.0;
    return all;
}

Vec3 toVec3(const Json& v) {
    return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

/// Resolves a display name to an object path (named objects, then objects[i].children[j]).
std::optional<ObjectPath> resolve(const SceneDescription& scene, const std::string& name) {
    if (auto p = findObjectByName(scene, name))
        return p;
    if (name.rfind("objects[", 0) != 0)
        return std::nullopt;
    ObjectPath path;
    size_t pos = 0;
    while ((pos = name.find('[', pos)) != std::string::npos) {
        size_t end = name.find(']', pos);
        if (end == std::string::npos)
            return std::nullopt;
        path.push_back(std::stoi(name.substr(pos + 1, end - pos - 1)));
        pos = end;
    }
    if (!findObject(scene, path))
        return std::nullopt;
    return path;
}

}  // namespace

PropertiesDock::PropertiesDock(StudioDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    layout->addWidget(scroll);
    form_ = new QWidget(scroll);
    layout_ = new QFormLayout(form_);
    scroll->setWidget(form_);
    connect(doc_, &StudioDocument::changed, this, [this](bool cameraOnly) {
        if (cameraOnly)
            return;
        Json now = shownNow();
        if (editing_)  // our own edit: the fields show it already
            shown_ = std::move(now);
        else if (now != shown_)
            rebuild();
    });
    connect(doc_, &StudioDocument::reset, this, [this] { showObject(QString()); });
    rebuild();
}

void PropertiesDock::showObject(const QString& name) {
    name_ = name;
    // During our own edit (a rename announces the new name) the field that made it is
    // still handling its event.
    if (editing_)
        scheduleRebuild();
    else
        rebuild();
}

void PropertiesDock::addRow(const QString& label, QWidget* field) {
    layout_->addRow(label, field);
}

void PropertiesDock::edit(const std::string& pointer, const Json& value, const QString& label) {
    editing_ = true;
    const bool applied = doc_->applyEdit(setValuePatch(doc_->json(), pointer, value), label);
    editing_ = false;
    // A rename changes how the selection is addressed.
    if (path_)
        name_ = QString::fromStdString(objectDisplayName(doc_->description(), *path_));
    // A refused value (the document has told the user why) must not stay in its field.
    if (!applied)
        scheduleRebuild();
}

void PropertiesDock::scheduleRebuild() {
    if (rebuildPending_)
        return;
    rebuildPending_ = true;
    QMetaObject::invokeMethod(
        this,
        [this] {
            rebuildPending_ = false;
            rebuild();
        },
        Qt::QueuedConnection);
}

void PropertiesDock::rebuild() {
    // Where the focus is: a row's label, and which of the field's widgets (a Vec3Edit has
    // three number fields); widgets built alike are found in the same order.
    QString focusLabel;
    qsizetype focusPart = -1;
    QWidget* focus = QApplication::focusWidget();
    for (int r = 0; focus && form_->isAncestorOf(focus) && r < layout_->rowCount(); ++r) {
        QLayoutItem* label = layout_->itemAt(r, QFormLayout::LabelRole);
        QLayoutItem* field = layout_->itemAt(r, QFormLayout::FieldRole);
        QWidget* w = field ? field->widget() : nullptr;
        if (!w || !label || !qobject_cast<QLabel*>(label->widget()) ||
            (w != focus && !w->isAncestorOf(focus)))
            continue;
        focusLabel = qobject_cast<QLabel*>(label->widget())->text();
        focusPart = w == focus ? -1 : w->findChildren<QWidget*>().indexOf(focus);
        break;
    }
    buildRows();
    for (int r = 0; !focusLabel.isEmpty() && r < layout_->rowCount(); ++r) {
        QLayoutItem* label = layout_->itemAt(r, QFormLayout::LabelRole);
        QLayoutItem* field = layout_->itemAt(r, QFormLayout::FieldRole);
        if (!label || !field || !field->widget() || !qobject_cast<QLabel*>(label->widget()) ||
            qobject_cast<QLabel*>(label->widget())->text() != focusLabel)
            continue;
        const QList<QWidget*> parts = field->widget()->findChildren<QWidget*>();
        // Once the new rows are shown (the layout shows them from the event loop).
        QPointer<QWidget> twin = focusPart < 0 ? field->widget() : parts.value(focusPart);
        QMetaObject::invokeMethod(
            this,
            [twin] {
                if (twin && !QApplication::focusWidget())
                    twin->setFocus(Qt::OtherFocusReason);
            },
            Qt::QueuedConnection);
        break;
    }
}

Json PropertiesDock::shownNow() const {
    return shownAt(resolve(doc_->description(), name_.toStdString()));
}

Json PropertiesDock::shownAt(const std::optional<ObjectPath>& path) const {
    if (!path)
        return nullptr;
    Json materials = Json::array();
    for (const auto& [m, _] : doc_->description().materials) materials.push_back(m);
    return {{"path", *path},
            {"title", objectDisplayName(doc_->description(), *path)},
            {"object", doc_->json().at(Json::json_pointer(objectPointer(*path)))},
            {"materials", std::move(materials)}};
}

void PropertiesDock::buildRows() {
    while (layout_->rowCount() > 0) layout_->removeRow(0);
    path_ = resolve(doc_->description(), name_.toStdString());
    shown_ = shownAt(path_);
    if (!path_) {
        addRow(QString(), new QLabel(tr("Select an object in the Scene panel."), form_));
        return;
    }
    const std::string base = objectPointer(*path_);
    const Json& object = doc_->json().at(Json::json_pointer(base));
    const QString title = QString::fromStdString(objectDisplayName(doc_->description(), *path_));

    auto* name = new QLineEdit(QString::fromStdString(object.value("name", "")), form_);
    connect(name, &QLineEdit::editingFinished, this, [this, name, base, title] {
        std::string text = name->text().trimmed().toStdString();
        const std::string was = doc_->json().at(Json::json_pointer(base)).value("name", "");
        if (text == was)
            return;
        if (text.empty()) {  // a slip, not a way to unname: names find objects
            Q_EMIT doc_->errorOccurred(tr("Rename %1: a name cannot be blank").arg(title));
            name->setText(QString::fromStdString(was));
            return;
        }
        editing_ = true;
        try {
            doc_->applyEdit(renameObjectPatch(doc_->scene(), *path_, text),
                            tr("Rename %1").arg(title));
        } catch (const Error& e) {
            Q_EMIT doc_->errorOccurred(QString::fromStdString(e.what()));
        }
        editing_ = false;
        // A rename changes how the selection is addressed. The field is rebuilt later:
        // this runs inside its own focus-out or key event, and rebuilding deletes it.
        name_ = QString::fromStdString(objectDisplayName(doc_->description(), *path_));
        scheduleRebuild();
    });
    addRow(tr("Name"), name);
    addRow(tr("Type"), new QLabel(QString::fromStdString(object.value("type", "")), form_));

    auto* material = new ChoiceField(form_);
    material->addItem(tr("(inherited)"), QString());
    for (const auto& [m, _] : doc_->description().materials)
        material->addItem(QString::fromStdString(m), QString::fromStdString(m));
    material->setCurrentIndex(
        std::max(0, material->findData(QString::fromStdString(object.value("material", "")))));
    connect(material, &QComboBox::activated, this, [this, material, base, title](int) {
        QString m = material->currentData().toString();
        editing_ = true;
        const bool applied =
            m.isEmpty()
                ? doc_->applyEdit(removeValuePatch(doc_->json(), base + "/material"),
                                  tr("Material of %1").arg(title))
                : doc_->applyEdit(setValuePatch(doc_->json(), base + "/material", m.toStdString()),
                                  tr("Material of %1").arg(title));
        editing_ = false;
        if (!applied)
            scheduleRebuild();
    });
    addRow(tr("Material"), material);

    // Transform: the three parts, written back as one object.
    Json transform = object.value("transform", Json::object());
    auto part = [&](const char* key, Vec3 fallback) {
        if (!transform.contains(key))
            return fallback;
        const Json& v = transform[key];
        return v.is_number() ? Vec3(v.get<double>()) : toVec3(v);
    };
    struct Part {
        const char* key;
        QString label;
        Vec3 value;
    };
    for (const Part& p : {Part{"translate", tr("Translate"), part("translate", Vec3(0.0))},
                          Part{"rotate_deg", tr("Rotate (°)"), part("rotate_deg", Vec3(0.0))},
                          Part{"scale", tr("Scale"), part("scale", Vec3(1.0))}}) {
        auto* field = new Vec3Edit(form_);
        field->setValue(p.value);
        std::string key = p.key;
        // The whole transform is written back, so an object without one gets it here.
        connect(field, &Vec3Edit::edited, this, [this, base, key, title](const Vec3& v, int) {
            Json t = doc_->json().at(Json::json_pointer(base)).value("transform", Json::object());
            t[key] = vec3Json(v);
            edit(base + "/transform", t, tr("Transform of %1").arg(title));
        });
        addRow(p.label, field);
    }

    const Json parameters = withOptionalKeys(object);
    for (const auto& [key, value] : parameters.items()) {
        if (key == "name" || key == "type" || key == "material" || key == "transform" ||
            key == "children")
            continue;
        const std::string pointer = base + "/" + pointerToken(key);
        const QString label = QString::fromStdString(key);
        if (value.is_number()) {
            auto* field = makeNumberField(-kFieldLimit, kFieldLimit, form_);
            field->setValue(value.get<double>());
            connect(field, &QDoubleSpinBox::valueChanged, this,
                    [this, pointer, label, title](double v) {
                        edit(pointer, v, tr("%1 of %2").arg(label, title));
                    });
            addRow(label, field);
        } else if (isVec3(value)) {
            auto* field = new Vec3Edit(form_);
            field->setValue(toVec3(value));
            connect(field, &Vec3Edit::edited, this,
                    [this, pointer, label, title](const Vec3& v, int) {
                        edit(pointer, vec3Json(v), tr("%1 of %2").arg(label, title));
                    });
            addRow(label, field);
        } else if (value.is_array()) {
            for (size_t i = 0; i < value.size(); ++i) {
                if (!isVec3(value[i]))
                    continue;
                auto* field = new Vec3Edit(form_);
                field->setValue(toVec3(value[i]));
                std::string at = pointer + "/" + std::to_string(i);
                connect(field, &Vec3Edit::edited, this,
                        [this, at, label, title](const Vec3& v, int) {
                            edit(at, vec3Json(v), tr("%1 of %2").arg(label, title));
                        });
                addRow(QString("%1[%2]").arg(label).arg(i), field);
            }
        }
    }
}

}  // namespace irt::studio
