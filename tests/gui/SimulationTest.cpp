// The simulation toolbar: run on a worker thread (the window keeps processing events and the
// view animates), pause, step, reset to the state from before the run.
#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTest>
#include <cmath>

#include "GuiTestSupport.h"
#include "JointEditor.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "session/SimulationController.h"
#include "ViewportWidget.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {
constexpr double kDegree = 3.14159265358979323846 / 180;
}

class SimulationTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void runPauseReset() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"}) QVERIFY(w->applyDofSetting(s));
        SimulationController* c = w->simulation();
        QVERIFY(c->realTime());
        JointEditor* j = w->jointEditor();
        const int row = j->findDof("link2rz");
        QCOMPARE(j->spinBox(row)->value(), 20.0);
        // 3 s of simulated time leaves room to pause part way on a busy machine.
        w->durationBox()->setValue(3.0);
        QCOMPARE(c->duration(), 3.0);
        const int edits = w->session()->undoStack()->count();
        QSignalSpy times(c, &SimulationController::timeChanged);
        int framesWhileRunning = 0;
        connect(w->viewport(), &ViewportWidget::frameShown, this, [&] { framesWhileRunning += c->isRunning(); });

        w->action("Run")->trigger();
        QCOMPARE(c->state(), SimulationController::State::Running);
        QVERIFY(!w->action("Run")->isEnabled());
        QVERIFY(w->action("Pause")->isEnabled());
        // Real time: a 1 s run takes about a second; meanwhile the event loop runs.
        // The view animates while it runs.
        QTRY_VERIFY_WITH_TIMEOUT(c->time() > 0.3 && framesWhileRunning >= 2, 20000);
        QVERIFY(times.count() >= 5);
        QCOMPARE(w->timeLabel()->text().trimmed(), QStringLiteral("t = %1 s").arg(c->time(), 0, 'f', 3));
        w->action("Pause")->trigger();
        QCOMPARE(c->state(), SimulationController::State::Paused);
        const double pausedAt = c->time();
        QVERIFY(pausedAt > 0.3 && pausedAt < 3.0);
        // The model fell (no equilibrium): the angles moved, and the editor shows them.
        const int index = w->session()->simulation()->findDof("link2rz");
        QVERIFY(std::abs(w->session()->positions()[index] - 20 * kDegree) > 1e-3);
        QVERIFY(std::abs(j->spinBox(row)->value() - 20.0) > 0.05);
        // Run continues to the end of the duration.
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        QVERIFY(std::abs(c->time() - 3.0) < 1e-9);
        const auto& samples = c->samples();
        QCOMPARE(samples.front().time, 0.0);
        for (std::size_t i = 1; i < samples.size(); ++i) QVERIFY(samples[i].time > samples[i - 1].time);
        QCOMPARE(samples.size(), std::size_t(301));
        QCOMPARE(w->session()->undoStack()->count(), edits);  // running edits no Document

        w->action("Reset")->trigger();
        QCOMPARE(c->state(), SimulationController::State::Idle);
        QCOMPARE(c->time(), 0.0);
        QCOMPARE(w->session()->positions()[index], 20 * kDegree);
        QCOMPARE(j->spinBox(row)->value(), 20.0);
        QVERIFY(c->samples().empty());
    }

    void stepAdvancesOneInterval() {
        TestWindow w = openWindow();
        QVERIFY(w->applyDofSetting("link1rz=10deg"));
        SimulationController* c = w->simulation();
        w->action("Step")->trigger();
        QCOMPARE(c->state(), SimulationController::State::Paused);
        QVERIFY(std::abs(c->time() - 0.01) < 1e-12);
        w->action("Step")->trigger();
        QVERIFY(std::abs(c->time() - 0.02) < 1e-12);
        QCOMPARE(c->samples().size(), std::size_t(3));
        w->action("Reset")->trigger();
        QCOMPARE(c->time(), 0.0);
        // The duration box edits Parameters/SimulationDuration (undoably).
        w->durationBox()->setValue(0.05);
        QCOMPARE(w->session()->model()->parameters.simulationDuration, 0.05);
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 30000);
        QVERIFY(std::abs(c->time() - 0.05) < 1e-12);
        w->action("Undo")->trigger();
        QCOMPARE(w->session()->model()->parameters.simulationDuration, 1.0);
        QCOMPARE(w->durationBox()->value(), 1.0);
    }

    void integratorFromTheToolbar() {
        TestWindow w = openWindow();
        QVERIFY(w->applyDofSetting("link1rz=20deg"));
        QComboBox* box = w->integratorBox();
        QCOMPARE(box->currentText(), QStringLiteral("Automatic"));
        const int cpodes = box->findText(QStringLiteral("CPodes"));
        QVERIFY(cpodes >= 0);
        box->setCurrentIndex(cpodes);
        emit box->activated(cpodes);  // as a user's choice does
        QCOMPARE(w->session()->model()->parameters.integrator, std::string("CPodes"));
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'), QStringLiteral("Undo Set Integrator"));
        w->action("RealTime")->setChecked(false);
        w->durationBox()->setValue(0.05);
        w->log()->clear();
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(w->simulation()->state(), SimulationController::State::Finished, 60000);
        QVERIFY2(w->log()->text().contains(QStringLiteral("integrator steps, CPodes, accuracy")),
                 qPrintable(w->log()->text()));
        w->action("Undo")->trigger();  // the duration
        w->action("Undo")->trigger();  // the integrator
        QCOMPARE(box->currentText(), QStringLiteral("Automatic"));
        QCOMPARE(w->session()->model()->parameters.integrator, std::string("Automatic"));
    }

    void perturbedRunLogsTheResponse() {
        // The push model: the log ends a run with the response summary `sinew simulate`
        // prints; the tutorial model, without perturbations, has none.
        TestWindow w = openWindow(QStringLiteral(SINEW_MODELS) + "/three_link_pendulum_push.nmcb");
        w->action("RealTime")->setChecked(false);
        w->durationBox()->setValue(0.8);
        w->log()->clear();
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(w->simulation()->state(), SimulationController::State::Finished,
                                  60000);
        const QString log = w->log()->text();
        QVERIFY2(log.contains(QStringLiteral("response to perturbations")), qPrintable(log));
        QVERIFY2(log.contains(QRegularExpression(QStringLiteral("link3rz  peak +[0-9.]+ deg at"))),
                 qPrintable(log));
        TestWindow plain = openWindow();
        plain->action("RealTime")->setChecked(false);
        plain->durationBox()->setValue(0.05);
        plain->log()->clear();
        plain->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(plain->simulation()->state(),
                                  SimulationController::State::Finished, 60000);
        QVERIFY(!plain->log()->text().contains(QStringLiteral("response to perturbations")));
    }

    void editStopsARun() {
        TestWindow w = openWindow();
        SimulationController* c = w->simulation();
        QVERIFY(w->applyDofSetting("link1rz=30deg"));
        w->action("Run")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(c->time() > 0.05, 20000);
        // Editing the model while it runs stops the run and shows the Document's state; the
        // run's samples stay on the timeline until the next run.
        QVERIFY(w->applyDofSetting("link1rz=5deg"));
        QVERIFY(!c->isRunning());
        QCOMPARE(c->state(), SimulationController::State::Idle);
        QCOMPARE(c->time(), 0.0);
        const int index = w->session()->simulation()->findDof("link1rz");
        QCOMPARE(w->session()->positions()[index], 5 * kDegree);
        const std::size_t kept = c->samples().size();
        QVERIFY(kept >= 5);
        QCOMPARE(c->shownSample(), -1);
        QVERIFY(w->timeline()->isEnabled());
        QVERIFY(w->action("Replay")->isEnabled());
        QVERIFY(w->log()->text().contains(
            QStringLiteral("its %1 samples stay on the timeline").arg(kept)));
        // The status bar and the toolbar tell the same time.
        QCOMPARE(w->timeLabel()->text().trimmed(), QStringLiteral("t = 0.000 s"));
        QVERIFY2(w->statusBar()->currentMessage().contains(
                     QStringLiteral("showing the file's state, t = 0.000 s")),
                 qPrintable(w->statusBar()->currentMessage()));
        // An undo keeps them too; the timeline still shows any of them.
        w->action("Undo")->trigger();
        QCOMPARE(c->samples().size(), kept);
        w->timeline()->setValue(3);
        QCOMPARE(c->shownSample(), 3);
        QCOMPARE(c->time(), c->samples()[3].time);
        QVERIFY(w->statusBar()->currentMessage().contains(
            QStringLiteral("t = %1 s").arg(c->time(), 0, 'f', 3)));
        w->action("Redo")->trigger();
        QCOMPARE(c->samples().size(), kept);
        // A run from the Document's state starts a new record.
        w->action("RealTime")->setChecked(false);
        w->durationBox()->setValue(0.05);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 20000);
        QCOMPARE(c->samples().size(), std::size_t(6));
        QCOMPARE(c->samples().front().positions[index], 5 * kDegree);
        w->action("RealTime")->setChecked(true);
        w->durationBox()->setValue(1.0);
        w->action("Reset")->trigger();
        QVERIFY(c->samples().empty());
        // Closing the window while running is safe too.
        w->action("Run")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(c->time() > 0.02, 20000);
        w.window.reset();
    }

    void equilibrateDuringARunAsksWhichPosture() {
        TestWindow w = openWindow();
        SimulationController* c = w->simulation();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(s));
        const auto* m0 = w->session()->model();
        const double before = m0->neurons[0].synapse;
        w->durationBox()->setValue(3.0);
        w->action("Run")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(c->time() > 0.05, 20000);
        // Cancel: nothing happens, the run goes on.
        w.prompts->equilibrateAnswer = UserPrompts::RunningEquilibrateChoice::Cancel;
        w->action("Equilibrate")->trigger();
        QCOMPARE(w.prompts->equilibrateQuestions, 1);
        QVERIFY(c->isRunning());
        // The posture it started from: the Document's 20 degrees, equilibrated; the run's
        // samples stay.
        w.prompts->equilibrateAnswer = UserPrompts::RunningEquilibrateChoice::StartPosture;
        w->log()->clear();
        w->action("Equilibrate")->trigger();
        QCOMPARE(w.prompts->equilibrateQuestions, 2);
        QVERIFY(!c->isRunning());
        QVERIFY(w->log()->text().contains(
            QStringLiteral("Attempting to set muscles and neurons to equilibrium")));
        const auto* m = w->session()->model();
        for (const char* dof : {"link1rz", "link2rz", "link3rz"})
            QCOMPARE(m->dof(*m->findDof(dof)).position, 20 * kDegree);
        QVERIFY(std::abs(m->neurons[0].synapse - before) > 1e-6 ||
                std::abs(m->neurons[2].synapse - 0.11) > 1e-6);
        QVERIFY(c->samples().size() >= 5);
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'),
                 QStringLiteral("Undo Equilibrate"));

        // The current posture: where the run is when asked.
        w->action("Undo")->trigger();
        w->action("Reset")->trigger();
        w->action("Run")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(c->time() > 0.05, 20000);
        w.prompts->equilibrateAnswer = UserPrompts::RunningEquilibrateChoice::CurrentPosture;
        w->action("Equilibrate")->trigger();
        QVERIFY(!c->isRunning());
        m = w->session()->model();
        const double link1 = m->dof(*m->findDof("link1rz")).position;
        QVERIFY2(std::abs(link1 - 20 * kDegree) > 1e-4, qPrintable(QString::number(link1)));
    }
};

QTEST_MAIN(SimulationTest)
#include "SimulationTest.moc"
