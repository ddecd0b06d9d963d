#pragma once
// Shared pieces of the GUI tests: a private preferences file and settings folder, a
// scriptable stand-in for the message boxes, and helpers to open the shipped models.
#include <QString>
#include <QStringList>
#include <memory>
#include <optional>

#include "UserPrompts.h"

namespace sinew::gui {
class MainWindow;
class ViewportWidget;
}

// The same namespace as tests/support's helpers: one test-support namespace.
namespace sinew::testing {

// Answers the main window's questions without a modal dialog and records them.
class StubPrompts : public gui::UserPrompts {
public:
    SaveChoice answer = SaveChoice::Discard;
    int saveQuestions = 0;
    QStringList errors;  // "title: text" of every error shown

    SaveChoice askSaveChanges(QWidget*, const QString&) override {
        ++saveQuestions;
        return answer;
    }
    void showError(QWidget*, const QString& title, const QString& text) override {
        errors << title + ": " + text;
    }
    RunningEquilibrateChoice equilibrateAnswer = RunningEquilibrateChoice::Cancel;
    int equilibrateQuestions = 0;
    RunningEquilibrateChoice askEquilibrateDuringRun(QWidget*, double, double) override {
        ++equilibrateQuestions;
        return equilibrateAnswer;
    }
    // Tools > Most Stable Equilibrium: these settings, or cancel when null.
    std::optional<gui::PatternStudySettings> patternStudy;
    bool askPatternStudy(QWidget*, gui::PatternStudySettings& settings) override {
        if (!patternStudy) return false;
        settings = *patternStudy;
        return true;
    }
};

// Points SINEW_PREFERENCES and the settings folder at a fresh temporary folder (call first,
// from initTestCase) and returns that folder.
QString isolateEnvironment();
QString modelPath(const char* file = "three_link_pendulum_muscles.nmcb");

struct TestWindow {
    std::shared_ptr<StubPrompts> prompts;
    std::unique_ptr<gui::MainWindow> window;
    gui::MainWindow* operator->() const { return window.get(); }
};
// A main window with stub prompts, shown, with the ten-muscle model open.
TestWindow openWindow(const QString& path = modelPath());

// Waits until the viewport shows a full-quality frame of its newest request.
bool waitSettled(gui::ViewportWidget* viewport, int timeoutMs = 60000);

}  // namespace sinew::testing
