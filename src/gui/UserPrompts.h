#pragma once
// The questions the main window asks the user, behind an interface so tests (and scripts)
// can answer them without a modal dialog. The default implementation uses QMessageBox.
#include <QString>

class QWidget;

namespace sinew::gui {

class UserPrompts {
public:
    enum class SaveChoice { Save, Discard, Cancel };
    enum class RunningEquilibrateChoice { StartPosture, CurrentPosture, Cancel };

    virtual ~UserPrompts() = default;
    // "The model has unsaved changes": save them, throw them away, or cancel the action.
    virtual SaveChoice askSaveChanges(QWidget* parent, const QString& documentName) = 0;
    // An error the user must see (an edit refused, a file that could not be saved).
    virtual void showError(QWidget* parent, const QString& title, const QString& text) = 0;
    // Equilibrate while a simulation runs: stop it and equilibrate the posture it started
    // from (at simulated time `startTime`), or the current one (at `now`), or neither.
    virtual RunningEquilibrateChoice askEquilibrateDuringRun(QWidget* parent, double startTime,
                                                             double now) = 0;
};

class MessageBoxPrompts : public UserPrompts {
public:
    SaveChoice askSaveChanges(QWidget* parent, const QString& documentName) override;
    void showError(QWidget* parent, const QString& title, const QString& text) override;
    RunningEquilibrateChoice askEquilibrateDuringRun(QWidget* parent, double startTime,
                                                     double now) override;
};

// For runs without a user (sinew-gui --screenshot): errors go to stderr, questions get the
// answer that changes nothing (Discard for a model about to be thrown away, Cancel).
class ConsolePrompts : public UserPrompts {
public:
    SaveChoice askSaveChanges(QWidget*, const QString&) override { return SaveChoice::Discard; }
    void showError(QWidget* parent, const QString& title, const QString& text) override;
    RunningEquilibrateChoice askEquilibrateDuringRun(QWidget*, double, double) override {
        return RunningEquilibrateChoice::Cancel;
    }
};

}  // namespace sinew::gui
