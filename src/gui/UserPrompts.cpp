#include "UserPrompts.h"

#include <QCheckBox>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
#include <cstdio>

#include "sinew/analysis/ActivationPatterns.h"

namespace sinew::gui {

UserPrompts::SaveChoice MessageBoxPrompts::askSaveChanges(QWidget* parent,
                                                          const QString& documentName) {
    QMessageBox box(QMessageBox::Warning, QCoreApplication::translate("UserPrompts", "Unsaved Changes"),
                    QCoreApplication::translate("UserPrompts", "%1 has unsaved changes.")
                        .arg(documentName),
                    QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, parent);
    box.setInformativeText(
        QCoreApplication::translate("UserPrompts", "Do you want to save them?"));
    box.setDefaultButton(QMessageBox::Save);
    switch (box.exec()) {
        case QMessageBox::Save: return SaveChoice::Save;
        case QMessageBox::Discard: return SaveChoice::Discard;
        default: return SaveChoice::Cancel;
    }
}

void MessageBoxPrompts::showError(QWidget* parent, const QString& title, const QString& text) {
    QMessageBox::warning(parent, title, text);
}

UserPrompts::RunningEquilibrateChoice MessageBoxPrompts::askEquilibrateDuringRun(QWidget* parent,
                                                                                 double startTime,
                                                                                 double now) {
    auto tr = [](const char* text) { return QCoreApplication::translate("UserPrompts", text); };
    QMessageBox box(QMessageBox::Question, tr("Equilibrate"),
                    tr("A simulation is running (t = %1 s).").arg(now, 0, 'f', 3),
                    QMessageBox::Cancel, parent);
    box.setInformativeText(
        tr("Stop it and equilibrate the posture it started from (t = %1 s), or the "
           "posture it has reached now?")
            .arg(startTime, 0, 'f', 3));
    QPushButton* start =
        box.addButton(tr("Equilibrate the &Start Posture"), QMessageBox::AcceptRole);
    QPushButton* current =
        box.addButton(tr("Equilibrate the &Current Posture"), QMessageBox::AcceptRole);
    box.setDefaultButton(start);
    box.exec();
    if (box.clickedButton() == start) return RunningEquilibrateChoice::StartPosture;
    if (box.clickedButton() == current) return RunningEquilibrateChoice::CurrentPosture;
    return RunningEquilibrateChoice::Cancel;
}

bool MessageBoxPrompts::askPatternStudy(QWidget* parent, PatternStudySettings& settings) {
    auto tr = [](const char* text) { return QCoreApplication::translate("UserPrompts", text); };
    QDialog dialog(parent);
    dialog.setWindowTitle(tr("Most Stable Equilibrium"));
    auto* form = new QFormLayout(&dialog);
    auto* samples = new QSpinBox(&dialog);
    samples->setRange(1, analysis::kMaxPatternSamples);
    samples->setValue(settings.samples);
    samples->setToolTip(
        tr("Muscle-force patterns drawn uniformly from those that hold the "
           "posture within the EqBounds; each one's stability is analysed"));
    auto* seed = new QSpinBox(&dialog);
    seed->setRange(0, 2147483647);
    seed->setValue(static_cast<int>(std::min<std::uint64_t>(settings.seed, 2147483647)));
    seed->setToolTip(tr("The same seed gives the same patterns"));
    auto* refine = new QCheckBox(tr("Refine the most stable pattern (Ipopt)"), &dialog);
    refine->setChecked(settings.refine);
    form->addRow(tr("&Patterns:"), samples);
    form->addRow(tr("&Seed:"), seed);
    form->addRow(refine);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    form->addRow(buttons);
    if (dialog.exec() != QDialog::Accepted) return false;
    settings.samples = samples->value();
    settings.seed = static_cast<std::uint64_t>(seed->value());
    settings.refine = refine->isChecked();
    return true;
}

void ConsolePrompts::showError(QWidget*, const QString& title, const QString& text) {
    std::fprintf(stderr, "sinew-gui: %s: %s\n", qPrintable(title), qPrintable(text));
}

}  // namespace sinew::gui
