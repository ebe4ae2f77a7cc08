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
    label_->setText("<table>" + rows + "</table>");
}

}  // namespace irt::studio
