// SPDX-License-Identifier: MIT
//
// The studio's preferences (threads, ε, memory cap, the cost model's threshold, light
// re-weighting on edits, navigation speed, autosave interval), stored in QSettings, and the
// dialog that edits them.
#pragma once

#include <QCheckBox>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QSpinBox>

namespace irt::studio {

struct Preferences {
    int threads = 0;          ///< render threads, 0 = every core
    double epsilon = 0.1;     ///< the viewport's refinement target (SPEC 3)
    int memoryCapMiB = 2048;  ///< interpolant and linetree memory cap
    /// The cost model's threshold (SPEC 6): build an interpolant only for a cell expected to
    /// cover this many pixels. InterpOptions::minPixels' default; a change remakes the
    /// viewport's renderers.
    double minPixels = 200.0;
    /// Light colour edits re-weight the stored per-light radiance instead of dropping the
    /// interpolants that see the light (InterpOptions::reweightLights).
    bool reweightLights = true;
    double navigationSpeed = 1.0;  ///< multiplier on orbit, pan, dolly and walk speed
    int autosaveSeconds = 60;      ///< 0 disables autosave

    /// The most render threads the dialog offers: 4 × the cores. Running more workers than
    /// the cores needs the process to raise oneTBB's limit (irt-studio's main does).
    static int maxThreads();

    static Preferences load();
    void save() const;
    bool operator==(const Preferences&) const = default;
};

class PreferencesDialog : public QDialog {
    Q_OBJECT
public:
    explicit PreferencesDialog(const Preferences& prefs, QWidget* parent = nullptr);
    Preferences preferences() const;

private:
    /// Shows p in the fields (the constructor's values, and Restore Defaults').
    void showPreferences(const Preferences& p);

    QSpinBox *threads_, *memory_, *autosave_;
    QDoubleSpinBox *epsilon_, *minPixels_, *speed_;
    QCheckBox* reweight_;
};

}  // namespace irt::studio
