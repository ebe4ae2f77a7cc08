// SPDX-License-Identifier: MIT
#include "studio/preferences.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <QDialogButtonBox>
#include <QFormLayout>
#include <QPushButton>
#include <QSettings>
#include <QThread>

namespace irt::studio {
namespace {

// The threshold's range: a cell of under a pixel is never worth an interpolant's 16 samples,
// and a cell of a million pixels is most of a frame.
constexpr double kMinPixelsLow = 1.0;
constexpr double kMinPixelsHigh = 1e6;
// The dialog's other ranges, which a hand-edited settings file is held to as well.
constexpr double kEpsilonLow = 0.001, kEpsilonHigh = 1.0;
constexpr int kMemoryLowMiB = 64, kMemoryHighMiB = 1 << 20;
constexpr double kSpeedLow = 0.05, kSpeedHigh = 20.0;
constexpr int kAutosaveHigh = 3600;

/// The setting `key` when it is a number in [lo, hi] (NaN is not), else `fallback`.
template <class T>
T setting(const QSettings& s, const char* key, T lo, T hi, T fallback) {
    const QVariant v = s.value(key);
    bool ok = false;
    T x{};
    if constexpr (std::is_integral_v<T>)
        x = v.toInt(&ok);
    else
        x = v.toDouble(&ok);
    return v.isValid() && ok && x >= lo && x <= hi ? x : fallback;
}

}  // namespace

int Preferences::maxThreads() {
    return 4 * std::max(1, QThread::idealThreadCount());
}

Preferences Preferences::load() {
    QSettings s;
    Preferences p;
    p.threads = std::clamp(s.value("preferences/threads", p.threads).toInt(), 0, maxThreads());
    // A value out of the dialog's range (a hand-edited settings file) is the default.
    const Preferences d;
    p.epsilon = setting(s, "preferences/epsilon", kEpsilonLow, kEpsilonHigh, d.epsilon);
    p.memoryCapMiB =
        setting(s, "preferences/memoryCapMiB", kMemoryLowMiB, kMemoryHighMiB, d.memoryCapMiB);
    p.minPixels = setting(s, "preferences/minPixels", kMinPixelsLow, kMinPixelsHigh, d.minPixels);
    p.reweightLights = s.value("preferences/reweightLights", d.reweightLights).toBool();
    p.navigationSpeed =
        setting(s, "preferences/navigationSpeed", kSpeedLow, kSpeedHigh, d.navigationSpeed);
    p.autosaveSeconds =
        setting(s, "preferences/autosaveSeconds", 0, kAutosaveHigh, d.autosaveSeconds);
    return p;
}

void Preferences::save() const {
    QSettings s;
    s.setValue("preferences/threads", threads);
    s.setValue("preferences/epsilon", epsilon);
    s.setValue("preferences/memoryCapMiB", memoryCapMiB);
    s.setValue("preferences/minPixels", minPixels);
    s.setValue("preferences/reweightLights", reweightLights);
    s.setValue("preferences/navigationSpeed", navigationSpeed);
    s.setValue("preferences/autosaveSeconds", autosaveSeconds);
}

PreferencesDialog::PreferencesDialog(const Preferences& p, QWidget* parent) : QDialog(parent) {
    setWindowTitle(tr("Preferences"));
    threads_ = new QSpinBox(this);
    threads_->setRange(0, Preferences::maxThreads());
    threads_->setSpecialValueText(tr("every core"));
    epsilon_ = new QDoubleSpinBox(this);
    epsilon_->setRange(kEpsilonLow, kEpsilonHigh);
    epsilon_->setDecimals(3);
    epsilon_->setSingleStep(0.01);
    memory_ = new QSpinBox(this);
    memory_->setRange(kMemoryLowMiB, kMemoryHighMiB);
    memory_->setSuffix(" MiB");
    minPixels_ = new QDoubleSpinBox(this);
    minPixels_->setObjectName("minPixels");
    minPixels_->setRange(kMinPixelsLow, kMinPixelsHigh);
    minPixels_->setDecimals(0);
    minPixels_->setSuffix(tr(" pixels"));
    minPixels_->setToolTip(
        tr("The cost model: an interpolant is built only for a linetree cell expected to cover "
           "at least this many pixels; smaller cells are traced. Lower interpolates more pixels "
           "and uses more memory. The paper used 12; %1 is the default.")
            .arg(Preferences{}.minPixels));
    reweight_ = new QCheckBox(tr("Re-weight light and ambient colour edits"), this);
    reweight_->setObjectName("reweightLights");
    reweight_->setToolTip(
        tr("A light colour or intensity edit, or an ambient colour edit, re-weights the "
           "stored per-light and ambient radiance of the interpolants instead of rebuilding "
           "the ones it reaches"));
    speed_ = new QDoubleSpinBox(this);
    speed_->setRange(kSpeedLow, kSpeedHigh);
    autosave_ = new QSpinBox(this);
    autosave_->setRange(0, kAutosaveHigh);
    autosave_->setSuffix(" s");
    autosave_->setSpecialValueText(tr("off"));
    showPreferences(p);
    auto* form = new QFormLayout(this);
    form->addRow(tr("Render threads"), threads_);
    form->addRow(tr("Error bound ε"), epsilon_);
    form->addRow(tr("Memory cap"), memory_);
    form->addRow(tr("Build interpolants for cells of"), minPixels_);
    form->addRow(QString(), reweight_);
    form->addRow(tr("Navigation speed"), speed_);
    form->addRow(tr("Autosave every"), autosave_);
    // Restore Defaults fills in the defaults; nothing is kept until OK, so Cancel undoes it.
    auto* buttons = new QDialogButtonBox(
        QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this,
            [this] { showPreferences(Preferences{}); });
    form->addRow(buttons);
}

void PreferencesDialog::showPreferences(const Preferences& p) {
    threads_->setValue(p.threads);
    epsilon_->setValue(p.epsilon);
    memory_->setValue(p.memoryCapMiB);
    minPixels_->setValue(p.minPixels);
    reweight_->setChecked(p.reweightLights);
    speed_->setValue(p.navigationSpeed);
    autosave_->setValue(p.autosaveSeconds);
}

Preferences PreferencesDialog::preferences() const {
    Preferences p;
    p.threads = threads_->value();
    p.epsilon = epsilon_->value();
    p.memoryCapMiB = memory_->value();
    p.minPixels = minPixels_->value();
    p.reweightLights = reweight_->isChecked();
    p.navigationSpeed = speed_->value();
    p.autosaveSeconds = autosave_->value();
    return p;
}

}  // namespace irt::studio
