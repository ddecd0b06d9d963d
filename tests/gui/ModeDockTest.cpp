// The Modes dock: the stability analysis's modes as a table, and the selected mode animated
// in the 3-D view as a display-only pose (the Document, the undo stack and the session's
// state untouched), stopped by clearing the selection, a run, an edit or closing the dock.
#include <QAction>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QImage>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <cmath>

#include "GuiTestSupport.h"
#include "JointEditor.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "ModeDock.h"
#include "session/ModelSession.h"
#include "session/SimulationController.h"
#include "ViewportWidget.h"
#include "sinew/analysis/ModeShape.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/io/Document.h"

using namespace sinew::gui;
using namespace sinew::testing;
namespace analysis = sinew::analysis;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180;
const char* const kJoints[] = {"link1rz", "link2rz", "link3rz"};

// The tutorial's posture through the joint editor, then F6.
void equilibrateAt20(TestWindow& w) {
    JointEditor* j = w->jointEditor();
    for (const char* name : kJoints) {
        const int row = j->findDof(name);
        QVERIFY(row >= 0);
        QDoubleSpinBox* spin = j->spinBox(row);
        spin->setFocus();
        spin->selectAll();
        QTest::keyClicks(spin, "20");
        QTest::keyClick(spin, Qt::Key_Return);
    }
    QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
    QTest::keyClick(w.window.get(), Qt::Key_F6);
    QVERIFY(w->modes()->hasReport());
}

// The angle (rad) each rotation DOF of `dofs` turns its body by from `from` to `to`: the
// body's rotation relative to its parent in both snapshots, compared about z (the tutorial's
// joints turn about z).
Eigen::VectorXd turns(const sinew::model::Model& m, const std::vector<std::string>& dofs,
                      const sinew::dynamics::Snapshot& from, const sinew::dynamics::Snapshot& to) {
    auto relative = [](const sinew::dynamics::Snapshot& s, int body) -> Eigen::Matrix3d {
        const auto& b = s.bodies[body];
        for (const auto& p : s.bodies)
            if (p.name == b.parent) return p.rotation.transpose() * b.rotation;
        return b.rotation;  // on ground
    };
    Eigen::VectorXd out(static_cast<Eigen::Index>(dofs.size()));
    for (std::size_t k = 0; k < dofs.size(); ++k) {
        const int body = m.findDof(dofs[k])->body;
        const Eigen::Matrix3d d = relative(from, body).transpose() * relative(to, body);
        out[static_cast<Eigen::Index>(k)] = std::atan2(d(1, 0), d(0, 0));
    }
    return out;
}

int findMode(const analysis::StabilityReport& r, analysis::ModeType type) {
    for (int i = 0; i < static_cast<int>(r.modes.size()); ++i)
        if (r.modes[i].type == type) return i;
    return -1;
}

}  // namespace

class ModeDockTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void tableListsTheModesAndTheSelectedOneMovesTheView() {
        TestWindow w = openWindow();
        equilibrateAt20(w);
        ModeDock* dock = w->modes();
        QTableWidget* table = dock->table();
        ViewportWidget* view = w->viewport();
        const sinew::model::Model& m = *w->session()->model();
        QVERIFY(w->log()->text().contains("STABILITY ANALYSIS"));  // the log keeps its text

        // The table is the report of the equilibrium (a fresh analysis of the stored model).
        sinew::dynamics::Simulation probe(m);
        analysis::StabilityOptions options;
        options.modeShapes = true;
        const analysis::StabilityReport expected = analysis::analyzeStability(probe, options);
        QVERIFY(expected.atEquilibrium);
        QCOMPARE(table->rowCount(), static_cast<int>(expected.modes.size()));
        int unstable = 0;
        for (int i = 0; i < table->rowCount(); ++i) {
            const analysis::Mode& e = expected.modes[i];
            QCOMPARE(table->item(i, ModeDock::IndexColumn)->text().toInt(), i + 1);
            QCOMPARE(table->item(i, ModeDock::TypeColumn)->text(),
                     QString::fromLatin1(analysis::toString(e.type)));
            QVERIFY(std::abs(table->item(i, ModeDock::RealColumn)->text().toDouble() - e.re) <=
                    1e-3 * std::max(1.0, std::abs(e.re)));
            QVERIFY(std::abs(table->item(i, ModeDock::ImaginaryColumn)->text().toDouble() - e.im) <=
                    1e-3 * std::max(1.0, std::abs(e.im)));
            unstable += e.type == analysis::ModeType::UNM;
        }
        // The tutorial: two unstable non-oscillatory modes, the fastest 4.105 1/s first.
        QCOMPARE(unstable, 2);
        QCOMPARE(table->item(0, ModeDock::TypeColumn)->text(), QStringLiteral("UNM"));
        QVERIFY(std::abs(table->item(0, ModeDock::RealColumn)->text().toDouble() - 4.105) < 5e-4);
        QVERIFY(table->item(0, ModeDock::TimeColumn)->text().startsWith("doubling"));

        // The equilibrium as drawn, before any mode.
        QVERIFY(waitSettled(view));
        QVERIFY(!view->showsPose());
        const sinew::dynamics::Snapshot equilibrium = view->shownSnapshot();
        const QImage equilibriumFrame = view->frame();
        const std::string text = w->session()->document()->toString();
        const int undoCount = w->session()->undoStack()->count();
        const int undoIndex = w->session()->undoStack()->index();
        const std::vector<double> positions = w->session()->positions();

        // Mode 1 selected: it plays, and the view draws poses other than the equilibrium.
        table->selectRow(0);
        QCOMPARE(dock->shownMode(), 0);
        QVERIFY(dock->isPlaying());
        QVERIFY(view->showsPose());
        QVERIFY(dock->caption()->text().startsWith(
            QString("Mode 1 of %1: UNM, lambda = 4.105 1/s, doubling time")
                .arg(table->rowCount())));
        const quint64 frames = view->frameCount();
        QElapsedTimer playing;
        playing.start();
        // Frames keep coming while it plays (how many in a given time is the machine's:
        // 18 in 300 ms offscreen, one under the sanitizers at a load of 6).
        QTest::qWait(300);
        QTRY_VERIFY_WITH_TIMEOUT(view->frameCount() >= frames + 3, 20000);
        qInfo("%d frames drawn in %lld ms of animation", int(view->frameCount() - frames),
              playing.elapsed());
        QVERIFY(dock->animationTime() > 0.25);

        // Paused at the sweep's extreme (s = 1): the offsets are the shape's position part,
        // the largest one the amplitude (15 degrees).
        QTest::mouseClick(dock->playButton(), Qt::LeftButton);
        QVERIFY(!dock->isPlaying());
        QCOMPARE(dock->amplitudeBox()->value(), 15.0);
        dock->seek(ModeDock::kRealSweepPeriod / 4);
        const auto n = static_cast<Eigen::Index>(expected.dofs.size());
        const Eigen::VectorXd shape = dock->report().modes[0].shape.head(n).real();
        auto checkExtreme = [&](double amplitude, double sign) {
            const Eigen::VectorXd offsets = dock->shownOffsets();
            QCOMPARE(offsets.size(), n);
            Eigen::Index largest = 0;
            shape.cwiseAbs().maxCoeff(&largest);
            const double ratio = offsets[largest] / shape[largest];
            QVERIFY((offsets - ratio * shape).cwiseAbs().maxCoeff() < 1e-12);
            QVERIFY(std::abs(offsets.cwiseAbs().maxCoeff() - amplitude) < 1e-12);
            QVERIFY(ratio * sign > 0);
            // What the view draws turns each joint by these offsets.
            const Eigen::VectorXd drawn =
                turns(m, expected.dofs, equilibrium, view->shownSnapshot());
            QVERIFY2((drawn - offsets).cwiseAbs().maxCoeff() < 1e-9,
                     qPrintable(QString("drawn %1, offsets %2").arg(drawn[0]).arg(offsets[0])));
        };
        checkExtreme(15 * kDegree, 1);
        QVERIFY(waitSettled(view));
        QVERIFY(view->frame() != equilibriumFrame);
        dock->seek(3 * ModeDock::kRealSweepPeriod / 4);  // the other extreme
        checkExtreme(15 * kDegree, -1);
        dock->amplitudeBox()->setValue(30);
        checkExtreme(30 * kDegree, -1);

        // Display only: the file, the undo stack and the session's state are as they were.
        QCOMPARE(w->session()->document()->toString(), text);
        QCOMPARE(w->session()->undoStack()->count(), undoCount);
        QCOMPARE(w->session()->undoStack()->index(), undoIndex);
        QCOMPARE(w->session()->positions(), positions);
        for (int i = 0; i < w->session()->simulation()->dofCount(); ++i)
            QCOMPARE(w->session()->simulation()->position(i), positions[i]);

        // Stopped (the selection cleared): the equilibrium again, pose and pixels.
        QVERIFY(dock->stopButton()->isEnabled());
        QTest::mouseClick(dock->stopButton(), Qt::LeftButton);
        QVERIFY(table->selectedItems().isEmpty());
        QCOMPARE(dock->shownMode(), -1);
        QVERIFY(!dock->isPlaying());
        QVERIFY(!view->showsPose());
        QVERIFY(turns(m, expected.dofs, equilibrium, view->shownSnapshot()).cwiseAbs().maxCoeff() ==
                0);
        QVERIFY(waitSettled(view));
        QCOMPARE(view->frame(), equilibriumFrame);
        QCOMPARE(w->session()->document()->toString(), text);
        QCOMPARE(w->session()->undoStack()->count(), undoCount);
    }

    void oscillatoryPairMovesAtItsFrequency() {
        TestWindow w = openWindow();
        equilibrateAt20(w);
        ModeDock* dock = w->modes();
        const int som = findMode(dock->report(), analysis::ModeType::SOM);
        QVERIFY(som >= 0);
        const analysis::Mode& mode = dock->report().modes[som];
        dock->table()->selectRow(som);
        QVERIFY(dock->motion().oscillatory);
        QVERIFY(dock->caption()->text().contains("period"));
        // The animation's clock is the wall clock.
        QElapsedTimer wall;
        wall.start();
        const double t0 = dock->animationTime();
        QTest::qWait(400);
        const double played = dock->animationTime() - t0;
        const double elapsed = static_cast<double>(wall.nsecsElapsed()) * 1e-9;
        QVERIFY2(std::abs(played - elapsed) < 0.03,
                 qPrintable(QString("played %1 s in %2 s").arg(played).arg(elapsed)));
        // Phase Im(lambda) t: half a period later the offsets are reversed, a whole one later
        // they are back.
        dock->setPlaying(false);
        dock->seek(0.1);
        const Eigen::VectorXd start = dock->shownOffsets();
        QVERIFY(start.cwiseAbs().maxCoeff() > 1e-3);
        QCOMPARE(dock->phaseAt(0.1), mode.im * 0.1);
        dock->seek(0.1 + mode.period / 2);
        QVERIFY((dock->shownOffsets() + start).cwiseAbs().maxCoeff() < 1e-9);
        dock->seek(0.1 + mode.period);
        QVERIFY((dock->shownOffsets() - start).cwiseAbs().maxCoeff() < 1e-9);
        // Its largest excursion over a period is the amplitude.
        double most = 0;
        for (int k = 0; k < 720; ++k)
            most = std::max(most, dock->motion().offsets(2 * kPi * k / 720).cwiseAbs().maxCoeff());
        QVERIFY(std::abs(most - 15 * kDegree) < 1e-4);
    }

    void runEditAndClosingStopTheAnimation() {
        TestWindow w = openWindow();
        equilibrateAt20(w);
        ModeDock* dock = w->modes();
        ViewportWidget* view = w->viewport();
        const int rows = dock->table()->rowCount();

        // A run: the animation stops; the table waits for the analysed state, which Reset
        // shows again.
        dock->table()->selectRow(0);
        QVERIFY(view->showsPose());
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QVERIFY(!view->showsPose());
        QCOMPARE(dock->shownMode(), -1);
        QVERIFY(!dock->table()->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(w->simulation()->state() == SimulationController::State::Finished,
                                 120000);
        QVERIFY(!dock->table()->isEnabled());
        QVERIFY(!view->showsPose());
        w->action("Reset")->trigger();
        QVERIFY(dock->table()->isEnabled());
        QCOMPARE(dock->table()->rowCount(), rows);
        dock->table()->selectRow(1);
        QCOMPARE(dock->shownMode(), 1);
        QVERIFY(view->showsPose());

        // Closing the dock stops it; shown again, a selection plays again.
        dock->close();
        QVERIFY(!view->showsPose());
        QVERIFY(!dock->isPlaying());
        dock->show();
        dock->raise();
        dock->table()->selectRow(0);
        QVERIFY(view->showsPose());
        // Behind another tab it plays on (the view shows it, not the dock).
        w->log()->raise();
        QTest::qWait(50);
        QVERIFY(dock->isPlaying());
        QVERIFY(view->showsPose());
        dock->raise();

        // An edit: another model, so the table empties.
        QString error;
        QVERIFY2(w->applyDofSetting("link1rz=21deg", &error), qPrintable(error));
        QVERIFY(!view->showsPose());
        QCOMPARE(dock->table()->rowCount(), 0);
        QVERIFY(!dock->hasReport());
        w->action("Undo")->trigger();
        QCOMPARE(dock->table()->rowCount(), 0);
        w->action("Stability")->trigger();  // Shift+F6 lists them again
        QCOMPARE(dock->table()->rowCount(), rows);
        dock->table()->selectRow(0);
        QVERIFY(view->showsPose());
        // Another file.
        QVERIFY(w->openFile(modelPath("three_link_pendulum.nmcb")));
        QVERIFY(!view->showsPose());
        QCOMPARE(dock->table()->rowCount(), 0);
    }

    void delayedFeedbackModesMoveToo() {
        // With delayed feedback the modes are the delay equation's roots; each has a shape
        // (a null vector of its characteristic matrix) and moves the joints.
        TestWindow w = openWindow(modelPath("three_link_pendulum_feedback.nmcb"));
        equilibrateAt20(w);
        ModeDock* dock = w->modes();
        QVERIFY(!dock->report().method.empty());
        QCOMPARE(dock->table()->rowCount(), static_cast<int>(dock->report().modes.size()));
        QVERIFY(dock->table()->rowCount() > 0);
        for (int row = 0; row < dock->table()->rowCount(); ++row) {
            dock->table()->selectRow(row);
            QVERIFY2(dock->shownMode() == row, qPrintable(dock->caption()->text()));
            QVERIFY(w->viewport()->showsPose());
            dock->setPlaying(false);
            dock->seek(dock->motion().oscillatory
                           ? 0.0
                           : ModeDock::kRealSweepPeriod / 4);  // an extreme of a real mode
            if (!dock->motion().oscillatory)
                QVERIFY(std::abs(dock->shownOffsets().cwiseAbs().maxCoeff() - 15 * kDegree) <
                        1e-12);
        }
    }
};

QTEST_MAIN(ModeDockTest)
#include "ModeDockTest.moc"
