// Live equilibration (Degrees of Freedom -> Equilibrate while dragging), the ten-muscle
// model at the tutorial's 20 degrees per joint, each iteration one slider step of 0.1 degree
// on link1rz (alternately up and down), every step of one drag (one undo step):
//   live_equilibrate   ModelSession + LiveEquilibrator, no window: the slider's edit
//                      (compile, Simulation), the request, the worker (its own Simulation, F6,
//                      stability), the queued delivery and the equilibrium's edit merged into
//                      the drag's undo step; counters edit_ms, worker_ms
//   live_drag_720p     the real MainWindow on Qt's offscreen platform, its 3-D view 1280 x 720,
//                      the slider held down: QSlider::setValue to the view showing the
//                      equilibrated posture (the viewport's own renderer thread and
//                      OffscreenRenderer, at one sample per pixel as during every drag; the
//                      3 x 3 frame follows when the drag pauses), every dock refreshing as it
//                      does for a user; counters slider_ms (setValue's own time: the edit
//                      and every dock's refresh), equilibrated_ms (slider to equilibrium
//                      written), frames (frames shown per step), view_width/height
#include "LiveBenchmarks.h"

#include <QApplication>
#include <QCheckBox>
#include <QSlider>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "BenchModels.h"
#include "JointEditor.h"
#include "LiveEquilibrator.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "ViewportWidget.h"
#include "sinew/model/DocumentEdits.h"

namespace sinew::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDegree = 3.14159265358979323846 / 180;

double ms(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}
benchmark::Counter average(double v) {
    return benchmark::Counter(v, benchmark::Counter::kAvgIterations);
}

std::unique_ptr<QTemporaryDir> folder;
std::unique_ptr<QApplication> app;

// One QApplication for the process, on the offscreen platform, with its settings and
// preferences in a temporary folder (ticking the box writes the preferences file).
QApplication* application() {
    if (!app) {
        folder = std::make_unique<QTemporaryDir>();
        const QTemporaryDir& dir = *folder;
        qputenv("QT_QPA_PLATFORM", "offscreen");
        qputenv("SINEW_PREFERENCES", (dir.path() + "/preferences.json").toUtf8());
        qputenv("XDG_CONFIG_HOME", (dir.path() + "/config").toUtf8());
        static int argc = 1;
        static char name[] = "sinew_bench";
        static char* argv[] = {name, nullptr};
        app = std::make_unique<QApplication>(argc, argv);
        QCoreApplication::setOrganizationName(QStringLiteral("SinewBench"));
        QCoreApplication::setApplicationName(QStringLiteral("sinew-bench"));
    }
    return app.get();
}

// Runs the event loop until done() (false after 10 s). It sleeps in the event loop until
// something arrives (a queued result, a frame): polling would take a core from the worker and
// the renderer. A timer wakes it now and then for the time-out.
template <class F>
bool spinUntil(F&& done) {
    const auto start = Clock::now();
    QTimer wake;
    wake.start(100);
    while (!done()) {
        if (ms(start, Clock::now()) > 10000) return false;
        QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents);
    }
    return true;
}

bool setTutorialPosture(gui::ModelSession& session) {
    return session.applyEdit(QStringLiteral("Set the tutorial's posture"), [](io::Document& doc) {
        bool ok = true;
        for (const char* dof : {"link1rz", "link2rz", "link3rz"})
            ok = model::setDofState(doc, dof, 20 * kDegree, 0) && ok;
        return ok;
    });
}

void liveEquilibrate(benchmark::State& state, const BenchModel& m) {
    application();
    gui::ModelSession session;
    if (!session.open(QString::fromStdString(m.path)) || !setTutorialPosture(session)) {
        state.SkipWithError("the model does not open");
        return;
    }
    gui::LiveEquilibrator live(&session);
    live.setEnabled(true);
    const QString key = QStringLiteral("drag:bench");
    double editMs = 0, workerMs = 0;
    bool up = false;
    for (auto _ : state) {
        up = !up;
        const double q = (20 + (up ? 0.1 : 0)) * kDegree;
        const quint64 applied = live.appliedCount();
        const auto t0 = Clock::now();
        // What JointEditor::setPosition does for a slider step of a drag.
        session.applyEdit(
            QStringLiteral("Set link1rz"),
            [q](io::Document& doc) { return model::setDofState(doc, "link1rz", q, 0); }, nullptr,
            key);
        const auto t1 = Clock::now();
        live.request(key);
        if (!spinUntil([&] { return live.appliedCount() > applied; })) {
            state.SkipWithError("no result within 10 s");
            return;
        }
        const auto t2 = Clock::now();
        state.SetIterationTime(ms(t0, t2) / 1e3);
        editMs += ms(t0, t1);
        workerMs += live.lastWorkerMs();
    }
    if (!live.summary().startsWith(QStringLiteral("Equilibrated"))) {
        state.SkipWithError(("not equilibrated: " + live.summary().toStdString()).c_str());
        return;
    }
    state.counters["edit_ms"] = average(editMs);
    state.counters["worker_ms"] = average(workerMs);
    state.counters["undo_steps"] = session.undoStack()->count();
}

void liveDrag720p(benchmark::State& state, const BenchModel& m) {
    application();
    gui::MainWindowOptions options;
    options.restoreWindowState = false;
    gui::MainWindow window(options);
    window.resize(2200, 1400);
    window.show();
    QCoreApplication::processEvents();
    // Make the 3-D view 1280 x 720 pixels: grow the window by what it lacks.
    gui::ViewportWidget* view = window.viewport();
    for (int attempt = 0; attempt < 3 && view->frameSize() != QSize(1280, 720); ++attempt) {
        const QSize lack = QSize(1280, 720) - view->frameSize();
        window.resize(window.size() + lack);
        QCoreApplication::processEvents();
    }
    if (!window.openFile(QString::fromStdString(m.path)) ||
        !setTutorialPosture(*window.session())) {
        state.SkipWithError("the model does not open");
        return;
    }
    gui::JointEditor* joints = window.jointEditor();
    joints->liveEquilibrationBox()->setChecked(true);
    gui::LiveEquilibrator* live = window.liveEquilibrator();
    QSlider* slider = joints->slider(joints->findDof(QStringLiteral("link1rz")));
    if (!spinUntil([&] { return view->isSettled(); })) {
        state.SkipWithError("the view never settled");
        return;
    }
    slider->setSliderDown(true);  // one drag: every step merges into one undo step
    const int start = slider->value();
    double equilibratedMs = 0, sliderMs = 0, frames = 0;
    bool up = false;
    for (auto _ : state) {
        up = !up;
        const quint64 applied = live->appliedCount(), shown = view->frameCount();
        const auto t0 = Clock::now();
        slider->setValue(start + (up ? 1 : 0));
        const auto tSet = Clock::now();
        Clock::time_point t1{};
        // Done when the equilibrium is in the Document and the frame drawn after it is shown.
        if (!spinUntil([&] {
                if (live->appliedCount() == applied) return false;
                if (t1 == Clock::time_point{}) t1 = Clock::now();
                return view->isUpToDate();
            })) {
            state.SkipWithError("no equilibrated frame within 10 s");
            return;
        }
        const auto t2 = Clock::now();
        state.SetIterationTime(ms(t0, t2) / 1e3);
        equilibratedMs += ms(t0, t1);
        sliderMs += ms(t0, tSet);
        frames += static_cast<double>(view->frameCount() - shown);
    }
    slider->setSliderDown(false);
    if (!live->summary().startsWith(QStringLiteral("Equilibrated"))) {
        state.SkipWithError(("not equilibrated: " + live->summary().toStdString()).c_str());
        return;
    }
    state.counters["equilibrated_ms"] = average(equilibratedMs);
    state.counters["frames"] = average(frames);
    state.counters["slider_ms"] = average(sliderMs);
    state.counters["view_width"] = view->frameSize().width();
    state.counters["view_height"] = view->frameSize().height();
    state.counters["undo_steps"] = window.session()->undoStack()->count();
    joints->liveEquilibrationBox()->setChecked(false);
}

}  // namespace

void finishLiveBenchmarks() {
    // Before main returns: a QApplication destroyed among the static destructors crashes.
    app.reset();
    folder.reset();
}

void registerLiveBenchmarks() {
    const BenchModel& ten = models().front();
    benchmark::RegisterBenchmark("live_equilibrate/ten_muscle",
                                 [&ten](benchmark::State& s) { liveEquilibrate(s, ten); })
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime();
    benchmark::RegisterBenchmark("live_drag_720p/ten_muscle",
                                 [&ten](benchmark::State& s) { liveDrag720p(s, ten); })
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime();
}

}  // namespace sinew::bench
