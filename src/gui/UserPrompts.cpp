#include "UserPrompts.h"

#include <QCoreApplication>
#include <QMessageBox>
#include <QPushButton>
#include <cstdio>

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

void ConsolePrompts::showError(QWidget*, const QString& title, const QString& text) {
    std::fprintf(stderr, "sinew-gui: %s: %s\n", qPrintable(title), qPrintable(text));
}

}  // namespace sinew::gui
