// SPDX-License-Identifier: MIT
//
// What the studio's file tests share: the bundled scenes, a file's bytes, and an answer to
// the next modal question.
#pragma once

#include <QAbstractButton>
#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QMessageBox>
#include <QString>
#include <QTest>
#include <QTimer>

namespace irt::studio::testing {

inline const QString kSceneDir = QStringLiteral(IRT_SOURCE_DIR "/scenes/");

/// The bytes of the file at `path` (none when it cannot be read).
inline QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

/// Writes `bytes` to the file at `path`, replacing it; false when it cannot.
inline bool writeAll(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}

/// The Scene changed on disk question of `window`, when it is up.
inline QMessageBox* sceneChangedQuestion(QWidget& window) {
    auto* box = window.findChild<QMessageBox*>(QStringLiteral("sceneChangedBox"));
    return box && box->isVisible() ? box : nullptr;
}

/// Whether that question comes up within 10 s (the watch reports a change soon after it).
inline bool askedAboutTheFile(QWidget& window) {
    QElapsedTimer clock;
    clock.start();
    while (!sceneChangedQuestion(window) && clock.elapsed() < 10000) QTest::qWait(20);
    return sceneChangedQuestion(window) != nullptr;
}

/// Answers the next modal question with `button` once it is up; *asked says whether one came,
/// and *text what it asked.
inline void answerNextQuestion(QMessageBox::StandardButton button, bool* asked = nullptr,
                               QString* text = nullptr) {
    QTimer::singleShot(100, [button, asked, text] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (asked)
            *asked = box != nullptr;
        if (box && text)
            *text = box->text();
        if (box)
            box->button(button)->click();
    });
}

}  // namespace irt::studio::testing
