// SPDX-License-Identifier: MIT
//
// The studio re-renders an edit incrementally (SPEC 8): a material colour edit made
// through the document (the museum's wall plaster), and its undo, keep the viewport's
// renderer (its interpolants move onto the edited scene), most interpolants survive, the
// statistics dock and status bar say so, and the refined frame equals a fresh base render
// of the edited scene within ε. Frames of the old scene no longer read the renderer. A
// light colour edit re-weights with the preference on and does not with it off; the
// preference persists and remakes renderers.
#include "viewport/pixel_inspector.h"
#include "viewport/viewport.h"

#include <algorithm>

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTest>

#include "edit/scene_edits.h"
#include "studio/main_window.h"
#include "studio/preferences.h"
#include "studio/stats_dock.h"
#include "studio_fixture.h"

using namespace irt;
using namespace irt::ui;
using namespace irt::studio;
using namespace irt::studio::testing;

class StudioIncrementalEditTest : public QObject {
    Q_OBJECT

    /// Edits (or undoes) through `act`, waits for the edit's refined frame and checks that
    /// the renderer was kept, the edit kept most interpolants, and the image is within ε of
    /// a fresh base render of the document. Returns the frame.
    FramePtr checkIncremental(Studio& studio, const std::function<void()>& act, const QString& kind,
                              bool expectInvalidated = true) {
        const FramePtr before = studio.viewport->latestFullFrame();
        if (!before || !before->renderer)
            return nullptr;
        std::uint32_t framesBefore = 0;
        {
            std::unique_lock<std::mutex> lock;
            const InterpRenderer* r = before->lockRenderer(lock);
            if (!r)
                return nullptr;
            framesBefore = r->frame();
        }
        const int from = int(studio.stats->count());
        act();
        std::vector<ViewportStats> seen;
        if (!waitRefined(
                *studio.stats, from, [](const ViewportStats& s) { return s.edit; }, &seen))
            return nullptr;
        const ViewportStats s = seen.back();
        const FramePtr after = studio.viewport->latestFullFrame();
        [&] {
            QVERIFY(after && after->refined && after->edit);
            QCOMPARE(after->epsilon, studio.viewport->settings().epsilon);
            QVERIFY(after->generation > before->generation);
            QVERIFY(after->state != before->state);
            // (a) The same renderer object (`before` holds it, so its address cannot have
            // been reused), which went on rendering: its frame count continues.
            QCOMPARE(after->renderer.get(), before->renderer.get());
            {
                std::unique_lock<std::mutex> lock;
                const InterpRenderer* r = after->lockRenderer(lock);
                QVERIFY(r);
                QVERIFY(r->frame() > framesBefore);
            }
            // The old frame no longer reads it: it refers to the edited scene now.
            {
                std::unique_lock<std::mutex> lock;
                bool busy = true;
                QVERIFY(!before->lockRenderer(lock, &busy));
                QVERIFY(!busy);
                const Image& img = before->frame.frame.image;
                QVERIFY(inspectPixel(*before, img.width() / 2, img.height() / 2).cell.isEmpty());
            }
            // (b) The edit's statistics: kept, most interpolants alive.
            QVERIFY(s.edit && s.editKept);
            QCOMPARE(s.editKind, kind);
            QVERIFY(s.editAlive > 0);
            // The first edit reaches the walls' interpolants. The frame after it traced the
            // walls from its pixel cache instead of rebuilding them, so an undo from the same
            // camera finds fewer (or none) to drop, and keeps pixels instead.
            if (expectInvalidated)
                QVERIFY(s.editInvalidated > 0);
            QVERIFY(s.editPixelsKept > 0);
            QVERIFY2(s.editInvalidated < s.editAlive,
                     qPrintable(
                         QString("%1 of %2 invalidated").arg(s.editInvalidated).arg(s.editAlive)));
            QVERIFY(s.sinceEditMs > 0.0);
            // The first full frame: interp at ε straight away when most survived, else base.
            const quint64 pixels = quint64(after->frame.frame.image.width()) *
                                   quint64(after->frame.frame.image.height());
            QCOMPARE(s.editDirect,
                     2 * s.editInvalidated < s.editAlive || 2 * s.editPixelsKept > pixels);
            bool sawBase = false;
            for (const ViewportStats& x : seen)
                if (x.edit && !x.preview && x.epsilon == 0.0)
                    sawBase = true;
            QCOMPARE(sawBase, !s.editDirect);
            const QString dock = studio.window.statsDock()->text();
            QVERIFY2(dock.contains("Invalidated") && dock.contains(kind), qPrintable(dock));
            const QString status = studio.window.statusBar()->currentMessage();
            QVERIFY2(status.startsWith("Edit (" + kind + ")"), qPrintable(status));
            // (c) Within ε of a fresh base render of the edited document.
            const VerifyResult v =
                againstFreshBase(*after, studio.window.document()->description());
            qInfo(
                "%s at %dx%d: %llu of %llu interpolants invalidated, %llu re-weighted, first "
                "full frame %s, refined %.0f ms after the edit; %llu violations",
                qPrintable(kind), after->frame.frame.image.width(),
                after->frame.frame.image.height(), (unsigned long long)s.editInvalidated,
                (unsigned long long)s.editAlive, (unsigned long long)s.editReweighted,
                s.editDirect ? "interp at eps" : "base", s.sinceEditMs,
                (unsigned long long)v.violations);
            QVERIFY2(v.violations == 0,
                     qPrintable(
                         QString("%1 violations, max ratio %2").arg(v.violations).arg(v.maxRatio)));
        }();
        return QTest::currentTestFailed() ? nullptr : after;
    }

    /// Edits (or undoes) through `act` and waits for the edit's refined frame, which must keep
    /// most of the last frame's pixels, come at ε straight away with no base frame before
    /// it, and lie within ε of a fresh base render of the document. Returns the frame (null
    /// when a check failed) and its statistics in `stats`.
    FramePtr checkDirect(Studio& studio, const std::function<void()>& act, ViewportStats* stats) {
        const int from = int(studio.stats->count());
        act();
        std::vector<ViewportStats> seen;
        if (!waitRefined(
                *studio.stats, from, [](const ViewportStats& s) { return s.edit; }, &seen))
            return nullptr;
        *stats = seen.back();
        const ViewportStats& s = *stats;
        const FramePtr after = studio.viewport->latestFullFrame();
        [&] {
            QVERIFY(after && after->refined && after->edit);
            const quint64 pixels = quint64(after->frame.frame.image.width()) *
                                   quint64(after->frame.frame.image.height());
            QVERIFY2(2 * s.editPixelsKept > pixels,
                     qPrintable(QString("%1 of %2 pixels kept").arg(s.editPixelsKept).arg(pixels)));
            QVERIFY(s.editDirect);
            for (const ViewportStats& x : seen)
                QVERIFY2(!(x.edit && !x.preview && x.epsilon == 0.0), "a base frame came first");
            const VerifyResult v =
                againstFreshBase(*after, studio.window.document()->description());
            QVERIFY2(v.violations == 0,
                     qPrintable(
                         QString("%1 violations, max ratio %2").arg(v.violations).arg(v.maxRatio)));
        }();
        return QTest::currentTestFailed() ? nullptr : after;
    }

private Q_SLOTS:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear();
    }

    void materialEditAndUndoAreIncremental() {
        Studio studio(kScenes + "museum.json");
        QVERIFY(studio.settle());
        StudioDocument* doc = studio.window.document();
        const Color original = doc->description().materials.at("plaster").diffuse;

        const FramePtr edited = checkIncremental(
            studio,
            [&] {
                QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/materials/plaster/diffuse",
                                                     vec3Json(Vec3(0.1, 0.6, 0.1))),
                                       "Diffuse"));
            },
            "material");
        QVERIFY(edited);
        QCOMPARE(doc->description().materials.at("plaster").diffuse, Color(0.1, 0.6, 0.1));
        QVERIFY(studio.settle());

        const FramePtr undone = checkIncremental(
            studio, [&] { doc->undoStack()->undo(); }, "material", false);
        QVERIFY(undone);
        QCOMPARE(doc->description().materials.at("plaster").diffuse, original);
        QCOMPARE(undone->renderer.get(), edited->renderer.get());
    }

    void movingALampShadesOnlyThatLampAgain() {
        // A light moved drops every interpolant (every ray tree records every light), but a
        // traced pixel keeps every other light's part: the first full frame after the move,
        // and after its undo, is interp at ε with no base frame before it, and within ε of
        // a fresh base render.
        Studio studio(kScenes + "shadows.json");
        QVERIFY(studio.settle());
        StudioDocument* doc = studio.window.document();
        const Vec3 original = doc->description().lights[0].position;
        for (const bool undo : {false, true}) {
            ViewportStats s;
            const FramePtr after = checkDirect(
                studio,
                [&] {
                    if (undo)
                        doc->undoStack()->undo();
                    else
                        QVERIFY(
                            doc->applyEdit(setValuePatch(doc->json(), "/lights/0/position",
                                                         vec3Json(original + Vec3(-1.5, 0.0, 0.5))),
                                           "Position"));
                },
                &s);
            QVERIFY(after);
            QCOMPARE(s.editKind, QString("light moved"));
            QCOMPARE(s.editInvalidated, s.editAlive);
            QVERIFY(after->frame.relitPixels > 0);
            QVERIFY(studio.settle());
        }
        QCOMPARE(doc->description().lights[0].position, original);
    }

    void ambientAndSkyEditsKeepThePixelsTheyCannotReach() {
        // A new ambient colour re-weights every interpolant, and a traced pixel without
        // reflections is moved to the new ambient part at its hit; a new sky colour keeps
        // every interpolant and pixel that never saw the sky. Either way, and after the
        // undo, the first full frame is interp at ε with no base frame before it, and within
        // ε of a fresh base render.
        Studio studio(kScenes + "shadows.json");
        QVERIFY(studio.settle());
        StudioDocument* doc = studio.window.document();
        const SettingsDesc original = doc->description().settings;
        struct Step {
            const char* kind;
            const char* path;
            Vec3 value;
            bool undo;
        };
        const Step steps[] = {{"ambient", "/settings/ambient", Vec3(0.2, 0.15, 0.1), false},
                              {"ambient", nullptr, Vec3(0.0), true},
                              {"background", "/settings/background", Vec3(0.9, 0.4, 0.2), false},
                              {"background", nullptr, Vec3(0.0), true}};
        for (const Step& step : steps) {
            ViewportStats s;
            const FramePtr after = checkDirect(
                studio,
                [&] {
                    if (step.undo)
                        doc->undoStack()->undo();
                    else
                        QVERIFY(doc->applyEdit(
                            setValuePatch(doc->json(), step.path, vec3Json(step.value)),
                            step.kind));
                },
                &s);
            QVERIFY(after);
            QCOMPARE(s.editKind, QString(step.kind));
            if (QString(step.kind) == "ambient") {
                QVERIFY(s.editReweighted > 0);
                QCOMPARE(s.editInvalidated + s.editReweighted, s.editAlive);
            } else {
                QCOMPARE(s.editInvalidated, quint64(0));  // a closed room: none sees the sky
            }
            QVERIFY(studio.settle());
        }
        QCOMPARE(doc->description().settings.ambient, original.ambient);
        QCOMPARE(doc->description().settings.background, original.background);
    }

    void lightColourEditReweightsOnlyWhenAsked() {
        Studio studio(kScenes + "shadows.json");
        QVERIFY(studio.settle());
        StudioDocument* doc = studio.window.document();
        auto lightEdit = [&](double scale) {
            const Color c = doc->description().lights[0].color * scale;
            QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/lights/0/color", vec3Json(c)),
                                   "Light colour"));
        };
        std::vector<ViewportStats> seen;
        int from = int(studio.stats->count());
        lightEdit(0.7);
        QVERIFY(waitRefined(
            *studio.stats, from, [](const ViewportStats& s) { return s.edit; }, &seen));
        const ViewportStats on = seen.back();
        QCOMPARE(on.editKind, QString("light colour"));
        QVERIFY(on.editKept && on.editAlive > 0 && on.editReweighted > 0);
        const FramePtr onFrame = studio.viewport->latestFullFrame();
        QCOMPARE(againstFreshBase(*onFrame, doc->description()).violations, quint64(0));
        QVERIFY(studio.settle());

        // The preference off: new renderers (the setting remakes them), no re-weighting.
        Preferences p = studio.window.preferences();
        p.reweightLights = false;
        from = int(studio.stats->count());
        Q_EMIT studio.window.preferencesChanged(p);
        QVERIFY(!studio.viewport->settings().reweightLights);
        QVERIFY(studio.settle(from));
        const FramePtr remade = studio.viewport->latestFullFrame();
        QVERIFY(remade->renderer != onFrame->renderer);
        QVERIFY(!remade->renderer->options().reweightLights);

        seen.clear();
        from = int(studio.stats->count());
        lightEdit(1.3);
        QVERIFY(waitRefined(
            *studio.stats, from, [](const ViewportStats& s) { return s.edit; }, &seen));
        const ViewportStats off = seen.back();
        qInfo(
            "light colour: re-weighting on %llu of %llu invalidated (%llu re-weighted), off "
            "%llu of %llu",
            (unsigned long long)on.editInvalidated, (unsigned long long)on.editAlive,
            (unsigned long long)on.editReweighted, (unsigned long long)off.editInvalidated,
            (unsigned long long)off.editAlive);
        QCOMPARE(off.editKind, QString("light colour"));
        QVERIFY(off.editKept);
        QCOMPARE(off.editReweighted, quint64(0));
        QVERIFY(off.editInvalidated > 0);  // the interpolants that see the light go
        // Re-weighting keeps a larger share of the interpolants than dropping does.
        QVERIFY2(double(on.editInvalidated) / double(on.editAlive) <
                     double(off.editInvalidated) / double(off.editAlive),
                 qPrintable(QString("on: %1 of %2, off: %3 of %4 invalidated")
                                .arg(on.editInvalidated)
                                .arg(on.editAlive)
                                .arg(off.editInvalidated)
                                .arg(off.editAlive)));
        QCOMPARE(studio.viewport->latestFullFrame()->renderer.get(), remade->renderer.get());
        QCOMPARE(
            againstFreshBase(*studio.viewport->latestFullFrame(), doc->description()).violations,
            quint64(0));
    }

    void minPixelsPreferenceReachesTheRenderers() {
        QCOMPARE(Preferences{}.minPixels, InterpOptions{}.minPixels);  // one default
        Studio studio(kScenes + "shadows.json");
        QVERIFY(studio.settle());
        const FramePtr before = studio.viewport->latestFullFrame();
        QCOMPARE(before->renderer->options().minPixels, InterpOptions{}.minPixels);

        Preferences p = studio.window.preferences();
        p.minPixels = 96;  // not the default: the renderers must be remade
        const int from = int(studio.stats->count());
        Q_EMIT studio.window.preferencesChanged(p);
        QCOMPARE(studio.viewport->settings().minPixels, std::optional<double>(96.0));
        QVERIFY(studio.settle(from));
        const FramePtr after = studio.viewport->latestFullFrame();
        QVERIFY(after->renderer != before->renderer);  // the setting remakes the renderers
        QCOMPARE(after->renderer->options().minPixels, 96.0);
        QCOMPARE(againstFreshBase(*after, studio.window.document()->description()).violations,
                 quint64(0));
    }

    void minPixelsPreferencePersists() {
        PreferencesDialog dialog(Preferences::load());
        auto* box = dialog.findChild<QDoubleSpinBox*>("minPixels");
        QVERIFY(box);
        QCOMPARE(box->value(), Preferences{}.minPixels);
        box->setValue(96);
        dialog.preferences().save();
        QCOMPARE(Preferences::load().minPixels, 96.0);
        // A hand-edited settings file: what is not a threshold falls back to the default.
        for (const QVariant& bad : {QVariant(-5.0), QVariant(0.0), QVariant("many")}) {
            QSettings().setValue("preferences/minPixels", bad);
            QCOMPARE(Preferences::load().minPixels, Preferences{}.minPixels);
        }
        Preferences{}.save();
    }

    void handEditedPreferencesOutOfRangeFallBackToTheDefaults() {
        // What the dialog cannot enter, the settings file cannot bring in: a NaN ε, a
        // negative memory cap, a speed of 0, an autosave interval of a day.
        const std::pair<const char*, QVariant> bad[] = {
            {"preferences/epsilon", std::nan("")},  {"preferences/epsilon", 0.0},
            {"preferences/memoryCapMiB", -5},       {"preferences/navigationSpeed", 0.0},
            {"preferences/autosaveSeconds", 86400}, {"preferences/autosaveSeconds", "soon"}};
        const Preferences d;
        for (const auto& [key, value] : bad) {
            Preferences{}.save();
            QSettings().setValue(key, value);
            const Preferences p = Preferences::load();
            QCOMPARE(p.epsilon, d.epsilon);
            QCOMPARE(p.memoryCapMiB, d.memoryCapMiB);
            QCOMPARE(p.navigationSpeed, d.navigationSpeed);
            QCOMPARE(p.autosaveSeconds, d.autosaveSeconds);
        }
        QSettings().setValue("preferences/autosaveSeconds", 0);  // off is a setting
        QCOMPARE(Preferences::load().autosaveSeconds, 0);
        Preferences{}.save();
    }

    void reweightPreferencePersists() {
        Preferences p;
        QVERIFY(p.reweightLights);  // on by default
        p.reweightLights = false;
        p.save();
        QVERIFY(!Preferences::load().reweightLights);
        PreferencesDialog dialog(Preferences::load());
        auto* box = dialog.findChild<QCheckBox*>("reweightLights");
        QVERIFY(box && !box->isChecked());
        box->setChecked(true);
        QVERIFY(dialog.preferences().reweightLights);
        dialog.preferences().save();
        QVERIFY(Preferences::load().reweightLights);
    }

    /// A user whose saved preferences hold an old default (the cost model's 48) gets the
    /// defaults back in one click; nothing is kept until OK.
    void restoreDefaultsFillsInEveryDefault() {
        Preferences p;
        p.threads = 1;
        p.epsilon = 0.25;
        p.memoryCapMiB = 512;
        p.minPixels = 48;
        p.reweightLights = false;
        p.navigationSpeed = 2.5;
        p.autosaveSeconds = 0;
        PreferencesDialog dialog(p);
        QCOMPARE(dialog.preferences(), p);  // every field shows what it was given
        auto* buttons = dialog.findChild<QDialogButtonBox*>();
        QVERIFY(buttons);
        QPushButton* restore = buttons->button(QDialogButtonBox::RestoreDefaults);
        QVERIFY(restore);
        restore->click();
        QCOMPARE(dialog.preferences(), Preferences{});
    }
};

QTEST_MAIN(StudioIncrementalEditTest)
#include "studio_incremental_edit_test.moc"
