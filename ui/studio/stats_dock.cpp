// SPDX-License-Identifier: MIT
#include "studio/stats_dock.h"

#include <QVBoxLayout>

namespace irt::studio {

StatsDock::StatsDock(QWidget* parent) : QWidget(parent) {
    label_ = new QLabel(tr("No frame yet."), this);
    label_->setTextFormat(Qt::RichText);
    label_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(label_);
    layout->addStretch(1);
}

void StatsDock::forgetLastEdit() {
    lastEdit_.reset();
    stats_.edit.reset();
    setStats(stats_);
}

void StatsDock::setStats(const RenderStats& s) {
    stats_ = s;
    QString rows;
    auto row = [&rows](const QString& k, const QString& v) {
        rows += QString("<tr><td>%1</td><td align='right'>%2</td></tr>").arg(k, v);
    };
    row(tr("Renderer"), s.renderer.toHtmlEscaped());
    row(tr("Frame"),
        QString("%1 × %2, %3 ms").arg(s.width).arg(s.height).arg(s.frameMs, 0, 'f', 1));
    row(tr("fps"), QString::number(s.fps, 'f', 2));
    for (const auto& [path, fraction] : s.pathFractions)
        row(tr("Pixels: %1").arg(path.toHtmlEscaped()),
            QString("%1 %").arg(100.0 * fraction, 0, 'f', 1));
    row(tr("ε"), QString::number(s.epsilon, 'g', 4));
    row(tr("Memory"), QString("%1 MiB").arg(s.memoryBytes / (1024.0 * 1024.0), 0, 'f', 1));
    row(tr("Interpolants"), QString::number(s.interpolants));
    if (s.edit)
        lastEdit_ = s.edit;
    if (lastEdit_) {
        const EditSummary& e = *lastEdit_;
        row(tr("Last edit"), e.kind.toHtmlEscaped());
        if (e.kept) {
            row(tr("Invalidated"),
                QString("%1 of %2 (%3 %)")
                    .arg(e.invalidated)
                    .arg(e.alive)
                    .arg(e.alive > 0 ? 100.0 * double(e.invalidated) / double(e.alive) : 0.0, 0,
                         'f', 1));
            row(tr("Re-weighted"), QString::number(e.reweighted));
            row(tr("Retinted"), QString::number(e.retinted));
            row(tr("Pixels kept"), QString::number(e.pixelsKept));
            row(tr("Found in"), QString("%1 ms").arg(e.findMs, 0, 'f', 2));
        } else {
            row(tr("Invalidated"), tr("all (renderers made afresh)"));
        }
        row(e.refined ? tr("Refined after") : tr("Updated after"),
            QString("%1 ms%2")
                .arg(e.latencyMs, 0, 'f', 0)
                .arg(e.direct ? tr(", at ε directly") : QString()));
    }
    label_->setText("<table>" + rows + "</table>");
}

}  // namespace irt::studio
