// SPDX-License-Identifier: MIT
#include "studio/preferences.h"

#include <algorithm>
#include <cmath>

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

}  // namespace

int Preferences::maxThreads() {
    return 4 * std::max(1, QThread::idealThreadCount());
}

Preferences Preferences::load() {
    QSettings s;
    Preferences p;
    p.threads = std::clamp(s.value("preferences/threads", p.threads).toInt(), 0, maxThreads());
    p.epsilon = s.value("preferences/epsilon", p.epsilon).toDouble();
    p.memoryCapMiB = s.value("preferences/memoryCapMiB", p.memoryCapMiB).toInt();
    p.minPixels = s.value("preferences/minPixels", p.minPixels).toDouble();
    if (!std::isfinite(p.minPixels) || p.minPixels < kMinPixelsLow || p.minPixels > kMinPixelsHigh)
        p.minPixels = Preferences{}.minPixels;  // a hand-edited settings file
    p.reweightLights = s.value("preferences/reweightLights", p.reweightLights).toBool();
    p.navigationSpeed = s.value("preferences/navigationSpeed", p.navigationSpeed).toDouble();
    p.autosaveSeconds = s.value("preferences/autosaveSeconds", p.autosaveSeconds).toInt();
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
    epsilon_->setRange(0.001, 1.0);
    epsilon_->setDecimals(3);
    epsilon_->setSingleStep(0.01);
    memory_ = new QSpinBox(this);
    memory_->setRange(64, 1 << 20);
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
    reweight_ = new QCheckBox(tr("Re-weight light colour edits"), this);
    reweight_->setObjectName("reweightLights");
    reweight_->setToolTip(
        tr("A light colour or intensity edit re-weights the stored per-light radiance of the "
           "interpolants instead of rebuilding the ones that see the light"));
    speed_ = new QDoubleSpinBox(this);
    speed_->setRange(0.05, 20.0);
    autosave_ = new QSpinBox(this);
    autosave_->setRange(0, 3600);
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
