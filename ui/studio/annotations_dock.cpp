// SPDX-License-Identifier: MIT
#include "studio/annotations_dock.h"

#include <QDateTime>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "studio/document.h"
#include "studio/widgets.h"

namespace irt::studio {

AnnotationsDock::AnnotationsDock(StudioDocument* doc, QWidget* parent)
    : QWidget(parent), doc_(doc) {
    list_ = new QListWidget(this);
    addOnObject_ = new QPushButton(tr("Note on selection"), this);
    auto* addAtPoint = new QPushButton(tr("Note at point"), this);
    auto* remove = new QPushButton(tr("Delete"), this);
    editor_ = new QWidget(this);
    auto* form = new QFormLayout(editor_);
    text_ = new QPlainTextEdit(editor_);
    text_->setMaximumHeight(80);
    auto* applyText = new QPushButton(tr("Apply text"), editor_);
    author_ = new QLineEdit(editor_);
    object_ = new ChoiceField(editor_);
    object_->setObjectName("pinnedTo");
    position_ = new Vec3Edit(editor_);
    view_ = new ChoiceField(editor_);
    auto* saveView = new QPushButton(tr("Save current camera as view"), editor_);
    form->addRow(tr("Text"), text_);
    form->addRow(QString(), applyText);
    form->addRow(tr("Author"), author_);
    form->addRow(tr("Pinned to"), object_);
    form->addRow(tr("Point"), position_);
    form->addRow(tr("View"), view_);
    form->addRow(QString(), saveView);

    layOutListDock(this, list_, {addOnObject_, addAtPoint, remove}, editor_);
    addKeyFor(list_, QKeySequence::Delete, remove);

    connect(addOnObject_, &QPushButton::clicked, this, [this] {
        if (!selectedObject_.isEmpty())
            addNote(tr("New note"), selectedObject_, Vec3(0.0));
    });
    setSelectedObject(QString());  // nothing selected yet: the button says what it needs
    connect(addAtPoint, &QPushButton::clicked, this,
            [this] { addNote(tr("New note"), QString(), doc_->description().camera.target); });
    connect(remove, &QPushButton::clicked, this, [this] {
        if (list_->currentRow() >= 0)
            edit(removeValuePatch(doc_->json(), pointer()), tr("Delete note"));
    });
    connect(applyText, &QPushButton::clicked, this, &AnnotationsDock::commitText);
    // Typed text also goes in when the field loses focus, and before another note shows.
    text_->installEventFilter(this);
    connect(author_, &QLineEdit::editingFinished, this, [this] {
        if (list_->currentRow() < 0)
            return;
        std::string a = author_->text().toStdString();
        edit(a.empty() ? removeValuePatch(doc_->json(), pointer() + "/author")
                       : setValuePatch(doc_->json(), pointer() + "/author", a),
             tr("Note author"));
    });
    connect(object_, &QComboBox::activated, this, [this](int) {
        if (list_->currentRow() < 0)
            return;
        QString o = object_->currentData().toString();
        Json note = doc_->json().at(Json::json_pointer(pointer()));
        if (o.isEmpty()) {
            note.erase("object");
            note["position"] = vec3Json(position_->value());
        } else {
            note.erase("position");
            note["object"] = o.toStdString();
        }
        edit(setValuePatch(doc_->json(), pointer(), note), tr("Note pin"));
    });
    connect(position_, &Vec3Edit::edited, this, [this](const Vec3& v, int) {
        if (list_->currentRow() < 0 ||
            !doc_->description().annotations[size_t(list_->currentRow())].position)
            return;
        edit(setValuePatch(doc_->json(), pointer() + "/position", vec3Json(v)), tr("Note point"));
    });
    connect(view_, &QComboBox::activated, this, [this](int) {
        if (list_->currentRow() < 0)
            return;
        std::string v = view_->currentData().toString().toStdString();
        edit(v.empty() ? removeValuePatch(doc_->json(), pointer() + "/view")
                       : setValuePatch(doc_->json(), pointer() + "/view", v),
             tr("Note view"));
    });
    connect(saveView, &QPushButton::clicked, this, &AnnotationsDock::saveCurrentView);
    connect(list_, &QListWidget::currentRowChanged, this, [this] {
        const int row = list_->currentRow();
        commitText();  // the note it was typed into, wherever that is now
        if (list_->currentRow() != row) {
            QSignalBlocker block(list_);
            list_->setCurrentRow(row);
        }
        showNote();
        emitFocus();
    });
    refreshOnChange(this, doc_, {"annotations", "views"}, &editing_, [this] { refreshList(); });
    // Objects added, renamed or deleted elsewhere are offered (or not) at once.
    connect(doc_, &StudioDocument::changed, this, [this](bool cameraOnly) {
        if (!cameraOnly)
            fillObjects();
    });
    refreshList();
}

std::string AnnotationsDock::pointer() const {
    return "/annotations/" + std::to_string(list_->currentRow());
}

bool AnnotationsDock::hasUncommittedText() const {
    return text_->document()->isModified() && noteIndex(textNote_) >= 0;
}

int AnnotationsDock::noteIndex(const std::string& id) const {
    const auto& notes = doc_->description().annotations;
    for (size_t i = 0; i < notes.size(); ++i)
        if (notes[i].id == id)
            return int(i);
    return -1;
}

std::optional<Json> AnnotationsDock::uncommittedTextPatch() const {
    const int index = noteIndex(textNote_);
    if (!text_->document()->isModified() || index < 0)
        return std::nullopt;
    const std::string text = text_->toPlainText().toStdString();
    if (doc_->description().annotations[size_t(index)].text == text)
        return std::nullopt;
    return setValuePatch(doc_->json(), "/annotations/" + std::to_string(index) + "/text", text);
}

bool AnnotationsDock::commitText() {
    const std::optional<Json> patch = uncommittedTextPatch();
    text_->document()->setModified(false);
    return !patch || edit(*patch, tr("Note text"));
}

bool AnnotationsDock::eventFilter(QObject* watched, QEvent* event) {
    if (watched == text_ && event->type() == QEvent::FocusOut)
        commitText();
    return QWidget::eventFilter(watched, event);
}

bool AnnotationsDock::edit(const Json& patch, const QString& label) {
    editing_ = true;
    bool ok = doc_->applyEdit(patch, label);
    editing_ = false;
    refreshList();
    return ok;
}

bool AnnotationsDock::addNote(const QString& text, const QString& object, const Vec3& position) {
    std::set<std::string> taken;
    for (const AnnotationDesc& a : doc_->description().annotations) taken.insert(a.id);
    std::string id = uniqueName("note", taken);
    Json note = {{"id", id}, {"text", text.toStdString()}};
    Json patch = Json::array();
    QString named;  // the name an unnamed object gets
    const SceneDescription& scene = doc_->description();
    if (object.isEmpty()) {
        note["position"] = vec3Json(position);
    } else if (findObjectByName(scene, object.toStdString())) {
        note["object"] = object.toStdString();
    } else if (const std::optional<ObjectPath> path =
                   findObjectByDisplayName(scene, object.toStdString())) {
        const Json& json = doc_->json().at(Json::json_pointer(objectPointer(*path)));
        const std::string name = uniqueName(json.value("type", "object"), objectNames(scene));
        patch = renameObjectPatch(doc_->scene(), *path, name);
        note["object"] = name;
        named = QString::fromStdString(name);
    } else {
        note["object"] = object.toStdString();  // the document says what is wrong with it
    }
    note["created"] = QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString();
    for (const Json& op : appendPatch(doc_->json(), "/annotations", note)) patch.push_back(op);
    if (!edit(patch, named.isEmpty() ? tr("Add note") : tr("Add note (naming %1)").arg(named)))
        return false;
    list_->setCurrentRow(list_->count() - 1);
    if (!named.isEmpty()) {
        setSelectedObject(named);
        Q_EMIT objectNamed(named);
    }
    return true;
}

void AnnotationsDock::setSelectedObject(const QString& name) {
    selectedObject_ = name;
    addOnObject_->setEnabled(!name.isEmpty());
    addOnObject_->setToolTip(name.isEmpty() ? tr("Select an object first")
                                            : tr("Pin a new note to %1").arg(name));
}

bool AnnotationsDock::saveCurrentView() {
    std::string name;
    Json patch = addViewPatch(doc_->scene(), doc_->description().camera, &name);
    if (list_->currentRow() >= 0)
        patch.push_back({{"op", "add"}, {"path", pointer() + "/view"}, {"value", name}});
    int row = list_->currentRow();
    bool ok = edit(patch, tr("Save view %1").arg(QString::fromStdString(name)));
    list_->setCurrentRow(row);
    return ok;
}

void AnnotationsDock::refreshList() {
    int keep = list_->currentRow();
    {
        QSignalBlocker block(list_);
        list_->clear();
        for (const AnnotationDesc& a : doc_->description().annotations)
            // Cut at 40 characters, not bytes: a cut byte would split a UTF-8 character.
            list_->addItem(QString::fromStdString(a.id) + ": " +
                           QString::fromStdString(a.text).left(40));
        list_->setCurrentRow(std::min(keep, list_->count() - 1));
    }
    showNote();
}

void AnnotationsDock::showNote() {
    int row = list_->currentRow();
    const SceneDescription& scene = doc_->description();
    editor_->setEnabled(row >= 0 && size_t(row) < scene.annotations.size());
    QSignalBlocker b1(object_), b2(view_), b3(author_), b4(text_);
    fillObjects();
    view_->clear();
    view_->addItem(tr("(none)"), QString());
    for (const ViewDesc& v : scene.views)
        view_->addItem(QString::fromStdString(v.name), QString::fromStdString(v.name));
    if (!editor_->isEnabled())
        return;
    const AnnotationDesc& a = scene.annotations[size_t(row)];
    // Text typed into this very note and not yet in the document stays (another dock's
    // edit refreshes this one).
    if (!(a.id == textNote_ && text_->document()->isModified())) {
        text_->setPlainText(QString::fromStdString(a.text));
        text_->document()->setModified(false);
        textNote_ = a.id;
    }
    author_->setText(QString::fromStdString(a.author));
    object_->setCurrentIndex(std::max(0, object_->findData(QString::fromStdString(a.object))));
    position_->setValue(a.position.value_or(Vec3(0.0)));
    position_->setEnabled(a.position.has_value());
    view_->setCurrentIndex(std::max(0, view_->findData(QString::fromStdString(a.view))));
}

void AnnotationsDock::fillObjects() {
    std::set<std::string> names = objectNames(doc_->description());
    if (names == shownObjects_ && object_->count() == int(names.size()) + 1)
        return;
    QSignalBlocker block(object_);
    const QVariant current = object_->currentData();
    object_->clear();
    object_->addItem(tr("(a point)"), QString());
    for (const std::string& n : names)
        object_->addItem(QString::fromStdString(n), QString::fromStdString(n));
    object_->setCurrentIndex(std::max(0, object_->findData(current)));
    shownObjects_ = std::move(names);
}

void AnnotationsDock::emitFocus() {
    int row = list_->currentRow();
    const SceneDescription& scene = doc_->description();
    if (row < 0 || size_t(row) >= scene.annotations.size())
        return;
    const AnnotationDesc& a = scene.annotations[size_t(row)];
    AnnotationFocus focus;
    focus.id = QString::fromStdString(a.id);
    if (const ViewDesc* v = scene.findView(a.view))
        focus.view = v->camera;
    focus.object = QString::fromStdString(a.object);
    focus.position = a.position;
    Q_EMIT annotationSelected(focus);
}

}  // namespace irt::studio
