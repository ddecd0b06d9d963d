#pragma once
// The questions the main window asks the user, behind an interface so tests (and scripts)
// can answer them without a modal dialog. The default implementation uses QMessageBox.
#include <QString>
#include <cstdint>

class QWidget;

namespace sinew::gui {

// Tools > Most Stable Equilibrium: how many patterns to sample, from which seed, and
// whether Ipopt refines the most stable one (as `sinew patterns` --samples, --seed,
// --no-refine).
struct PatternStudySettings {
    int samples = 1000;
    std::uint64_t seed = 1;
    bool refine = true;
};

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
    // The settings of an activation-pattern study, starting from `settings`; false: cancel.
    virtual bool askPatternStudy(QWidget* parent, PatternStudySettings& settings) = 0;
};

class MessageBoxPrompts : public UserPrompts {
public:
    SaveChoice askSaveChanges(QWidget* parent, const QString& documentName) override;
    void showError(QWidget* parent, const QString& title, const QString& text) override;
    RunningEquilibrateChoice askEquilibrateDuringRun(QWidget* parent, double startTime,
                                                     double now) override;
    bool askPatternStudy(QWidget* parent, PatternStudySettings& settings) override;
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
    bool askPatternStudy(QWidget*, PatternStudySettings&) override { return false; }
};

}  // namespace sinew::gui
