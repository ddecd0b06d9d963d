// The seed's equilibration in the GUI: joint angles through the joint editor, F6, the log,
// the new activations in the Document (one undoable edit), and a simulation that holds still.
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSlider>
#include <QRegularExpression>
#include <QStatusBar>
#include <QTableWidget>
#include <QTest>
#include <QToolBar>
#include <QToolButton>
#include <cmath>

#include "EquilibrationEditor.h"
#include "GuiTestSupport.h"
#include "JointEditor.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "session/SimulationController.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/io/Document.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;
const char* const kJoints[] = {"link1rz", "link2rz", "link3rz"};

std::vector<double> synapses(const sinew::model::Model& m) {
    std::vector<double> s;
    for (const auto& n : m.neurons) s.push_back(n.synapse);
    return s;
}

QToolButton* toolButton(MainWindow* w, const char* action) {
    auto* bar = w->findChild<QToolBar*>("SimulationToolBar");
    return bar ? qobject_cast<QToolButton*>(bar->widgetForAction(w->action(action))) : nullptr;
}

void setJointsTo20(TestWindow& w) {
    JointEditor* j = w->jointEditor();
    for (const char* name : kJoints) {
        const int row = j->findDof(name);
        QVERIFY(row >= 0);
        QDoubleSpinBox* spin = j->spinBox(row);
        QVERIFY(spin->isVisible());
        spin->setFocus();
        spin->selectAll();
        QTest::keyClicks(spin, "20");
        QTest::keyClick(spin, Qt::Key_Return);
    }
}

}  // namespace

class EquilibrateTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void jointAnglesThenF6ThenHoldsStill() {
        TestWindow w = openWindow();
        setJointsTo20(w);
        const sinew::model::Model* m = w->session()->model();
        for (const char* name : kJoints) QCOMPARE(m->dof(*m->findDof(name)).position, 20 * kDegree);
        QCOMPARE(w->session()->undoStack()->count(), 3);
        const std::vector<double> before = synapses(*m);

        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        QTest::keyClick(w.window.get(), Qt::Key_F6);
        const QString log = w->log()->text();
        // The seed's log: states, the QP table, the states again, the stability block.
        for (const char* part : {"Index State", "Minimize:", "Muscle -----", "MuscleLink12B",
                                 "AEQ*X-BEQ", "Attempting to set muscles and neurons to equilibrium...",
                                 "STABILITY ANALYSIS", "UNstable non-oscillatory modes", "DoublingTime"})
            QVERIFY2(log.contains(QString::fromLatin1(part)), part);

        m = w->session()->model();
        const std::vector<double> after = synapses(*m);
        int changed = 0;
        for (std::size_t i = 0; i < after.size(); ++i) changed += std::abs(after[i] - before[i]) > 1e-6;
        QVERIFY(changed >= 5);
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'), QStringLiteral("Undo Equilibrate"));
        QVERIFY(w->session()->isModified());

        // The equilibrium's growth rate bounds how long "still" can last.
        double window = 1.0;
        {
            sinew::dynamics::Simulation probe(*m);
            const auto report = sinew::analysis::analyzeStability(probe);
            QVERIFY(report.atEquilibrium);
            if (report.maxGrowthRate() > 0) window = std::min(window, std::log(1000.0) / report.maxGrowthRate());
        }

        // Run from the toolbar (as fast as it computes).
        w->action("RealTime")->setChecked(false);
        QToolButton* run = toolButton(w.window.get(), "Run");
        QVERIFY(run);
        QTest::mouseClick(run, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(w->simulation()->state() == SimulationController::State::Finished, 120000);
        QCOMPARE(w->simulation()->lastStatus(), sinew::dynamics::RunStatus::Completed);
        const auto& samples = w->simulation()->samples();
        QVERIFY(samples.size() >= 100);
        QVERIFY(samples.back().time >= 1.0 - 1e-9);
        double worst = 0;
        for (const auto& s : samples) {
            if (s.time > window + 1e-9) break;
            for (const char* name : kJoints) {
                const auto ref = m->findDof(name);
                const int index = w->session()->simulation()->findDof(name);
                worst = std::max(worst, std::abs(s.positions[index] - m->dof(*ref).position));
            }
        }
        QVERIFY2(worst < 1e-6, qPrintable(QString("max drift %1 rad within %2 s").arg(worst).arg(window)));
        // The equilibrium survives undo/redo: undo gives the old activations back.
        w->action("Undo")->trigger();
        QCOMPARE(synapses(*w->session()->model()), before);
        w->action("Redo")->trigger();
        QCOMPARE(synapses(*w->session()->model()), after);
    }

    void seedTablesReproduced() {
        // The seed's two solutions: 20 degrees per joint, then the bi-articular muscles'
        // linear cost set to 1 in the equilibration editor.
        TestWindow w = openWindow();
        setJointsTo20(w);
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        QTest::keyClick(w.window.get(), Qt::Key_F6);
        QVERIFY(w->log()->text().contains(
            "8                            MuscleLink12B     2.268     3.040    75.554    28.905"));
        EquilibrationEditor* e = w->equilibrationEditor();
        QTableWidget* t = e->table();
        t->clearSelection();
        for (const char* n : {"NeuronLink12A", "NeuronLink12B", "NeuronLink23A", "NeuronLink23B"})
            t->item(e->findNeuron(n), EquilibrationEditor::CCostColumn)->setSelected(true);
        t->item(e->findNeuron("NeuronLink23B"), EquilibrationEditor::CCostColumn)->setText("1");
        w->log()->clear();
        QTest::mouseClick(e->equilibrateButton(), Qt::LeftButton);
        const QString log = w->log()->text();
        for (const char* row : {"2                             MuscleLink1B     3.944     4.689    74.668    33.415",
                                "4                             MuscleLink2B     3.944     4.689    74.668    17.614",
                                "8                            MuscleLink12B    79.411     3.040    75.554     3.040"})
            QVERIFY2(log.contains(QString::fromLatin1(row)), row);
        // The Output column shows the new activations.
        const double out = t->item(e->findNeuron("NeuronLink1B"), EquilibrationEditor::ActivationColumn)->text().toDouble();
        QCOMPARE(out, std::round(w->session()->model()->neurons[e->findNeuron("NeuronLink1B")].synapse * 1000) / 1000);
    }

    void infeasibleSaysWhyInTheTablesUnits() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(s));
        // Muscles far too weak to hold the posture.
        QVERIFY(w->session()->applyEdit(QStringLiteral("Weaken"), [](sinew::io::Document& doc) {
            for (auto* muscles : sinew::io::children(doc.root(), "Muscles"))
                for (auto* muscle : sinew::io::children(muscles, "Muscle"))
                    sinew::io::setText(sinew::io::firstChild(muscle, "MaxForce"), "0.01");
            return true;
        }));
        w->log()->clear();
        QVERIFY(!w->equilibrate());
        const QString log = w->log()->text();
        // The message is shown to the user, not only logged.
        QCOMPARE(w.prompts->errors.size(), 1);
        const QString shown = w.prompts->errors.front();
        QVERIFY2(shown.contains(QStringLiteral("cannot be balanced")), qPrintable(shown));
        QVERIFY(shown.contains(QStringLiteral(" N m of torque")));
        QVERIFY(log.contains(QStringLiteral("Units: C, LB, UB and X are muscle forces (N)")));
        QVERIFY(
            log.contains(QStringLiteral("one column per unlocked DOF: link1rz link2rz link3rz")));
        // The accelerations the message names are the printed AEQ*X-BEQ row, digit for digit.
        const QStringList lines = log.split('\n');
        const int at = lines.indexOf(QStringLiteral("------------ AEQ*X-BEQ ------------"));
        QVERIFY(at >= 0);
        const QStringList table = lines[at + 1].split(' ', Qt::SkipEmptyParts);
        QCOMPARE(table.size(), 3);
        const QRegularExpression acc(QStringLiteral("(link\\drz) (-?\\d+\\.\\d{5}) rad/s\\^2"));
        QStringList said;
        for (auto it = acc.globalMatch(shown); it.hasNext();) said << it.next().captured(2);
        QCOMPARE(said, table);
        // The status bar says it once.
        const QString status = w->statusBar()->currentMessage();
        QVERIFY2(status.startsWith(
                     QStringLiteral("Not equilibrated. Infeasible: the muscles cannot hold")),
                 qPrintable(status));
        QVERIFY(!status.contains(QStringLiteral("nfeasible: Infeasible")));
    }

    void editorRefusesTextAloud() {
        TestWindow w = openWindow();
        EquilibrationEditor* e = w->equilibrationEditor();
        const int row = e->findNeuron("NeuronLink2A");
        const int edits = w->session()->undoStack()->count();
        e->table()->item(row, EquilibrationEditor::CCostColumn)->setText("abc");
        QCOMPARE(w.prompts->errors.size(), 1);
        QVERIFY2(w.prompts->errors[0].contains("'abc' is not a number"),
                 qPrintable(w.prompts->errors[0]));
        QVERIFY(w.prompts->errors[0].contains("EqCCost of NeuronLink2A"));
        QCOMPARE(e->table()->item(row, EquilibrationEditor::CCostColumn)->text(),
                 QStringLiteral("0"));
        QCOMPARE(w->session()->undoStack()->count(), edits);
    }

    void sliderTurnsAJointFromWhereItIs() {
        TestWindow w = openWindow();
        JointEditor* j = w->jointEditor();
        const int row = j->findDof("link2rz");
        QSlider* slider = j->slider(row);
        // A joint wound round many times: the spin box shows it all, the slider within a turn.
        QVERIFY(w->applyDofSetting("link2rz=2665deg"));
        QCOMPARE(j->spinBox(row)->value(), 2665.0);
        QCOMPARE(slider->value(), 1450);  // 2665 - 7 * 360 = 145 degrees
        // Moving the slider turns the joint by as much, from where it is.
        slider->setValue(1500);
        const auto* m = w->session()->model();
        QVERIFY(std::abs(m->dof(*m->findDof("link2rz")).position - 2670 * kDegree) < 1e-9);
        QCOMPARE(slider->value(), 1500);
        // Shift+drag is ten times finer than a plain drag.
        QVERIFY(w->applyDofSetting("link2rz=0deg"));
        slider->show();
        const QPoint handle(slider->width() / 2, slider->height() / 2);
        QTest::mousePress(slider, Qt::LeftButton, Qt::ShiftModifier, handle);
        QTest::mouseMove(slider, handle + QPoint(40, 0));
        QTest::mouseRelease(slider, Qt::LeftButton, Qt::ShiftModifier, handle + QPoint(40, 0));
        m = w->session()->model();
        const double fine = m->dof(*m->findDof("link2rz")).position / kDegree;
        const double plain = 40.0 * 360 / slider->width();  // what a plain 40 px drag would do
        QVERIFY2(fine > 0 && std::abs(fine - plain / 10) < 0.2,
                 qPrintable(QStringLiteral("%1 degrees for a 40 px Shift+drag (plain: %2)")
                                .arg(fine)
                                .arg(plain)));
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'),
                 QStringLiteral("Undo Set link2rz"));
        w->action("Undo")->trigger();  // one drag, one step
        m = w->session()->model();
        QCOMPARE(m->dof(*m->findDof("link2rz")).position, 0.0);
    }

    void equilibrationEditorSetsCosts() {
        TestWindow w = openWindow();
        EquilibrationEditor* e = w->equilibrationEditor();
        QTableWidget* t = e->table();
        QCOMPARE(t->rowCount(), 10);
        // The seed: linear cost 1 for the four bi-articular muscles, set together.
        t->clearSelection();
        const QStringList bi = {"NeuronLink12A", "NeuronLink12B", "NeuronLink23A", "NeuronLink23B"};
        for (const QString& n : bi) {
            const int r = e->findNeuron(n);
            QVERIFY(r >= 0);
            t->item(r, EquilibrationEditor::CCostColumn)->setSelected(true);
        }
        t->item(e->findNeuron("NeuronLink12A"), EquilibrationEditor::CCostColumn)->setText("1");
        const sinew::model::Model* m = w->session()->model();
        for (const auto& n : m->neurons)
            QCOMPARE(n.eqCCost, bi.contains(QString::fromStdString(n.name)) ? 1.0 : 0.0);
        QCOMPARE(w->session()->undoStack()->count(), 1);
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'), QStringLiteral("Undo Set EqCCost of 4 neurons"));
        // EquilibrationType from the drop-down; EqQCost only editable for UserDefined.
        QVERIFY(!(t->item(0, EquilibrationEditor::QCostColumn)->flags() & Qt::ItemIsEditable));
        QComboBox* type = e->typeBox();
        type->setCurrentIndex(2);
        emit type->activated(2);
        QCOMPARE(w->session()->model()->parameters.equilibrationType, sinew::model::EquilibrationType::UserDefined);
        QVERIFY(t->item(0, EquilibrationEditor::QCostColumn)->flags() & Qt::ItemIsEditable);
        t->clearSelection();
        QVERIFY(e->setValue(0, EquilibrationEditor::QCostColumn, 2.5));
        QCOMPARE(*w->session()->model()->neurons[0].eqQCost, 2.5);
        // Bounds; a reversed pair is refused (the compiler says why) and the old one kept.
        QVERIFY(e->setValue(1, EquilibrationEditor::UpperColumn, 0.9));
        QCOMPARE(w->session()->model()->neurons[1].eqUpper, 0.9);
        QVERIFY(!e->setValue(1, EquilibrationEditor::LowerColumn, 0.95));
        QCOMPARE(w->session()->model()->neurons[1].eqLower, 0.01);
        QCOMPARE(t->item(1, EquilibrationEditor::LowerColumn)->text(), QStringLiteral("0.01"));
        QVERIFY(!w.prompts->errors.isEmpty());
        // The button equilibrates (UserDefined with one quadratic cost may be infeasible or
        // not; either way the log says what happened).
        w->log()->clear();
        type->setCurrentIndex(0);
        emit type->activated(0);
        QTest::mouseClick(e->equilibrateButton(), Qt::LeftButton);
        QVERIFY(w->log()->text().contains("Minimize:"));
    }

    void postureStoreAndRecall() {
        TestWindow w = openWindow();
        setJointsTo20(w);
        JointEditor* j = w->jointEditor();
        QVERIFY(j->storePosture("bent20"));
        QVERIFY(j->postureBox()->findText("bent20") >= 0);
        QTest::mouseClick(j->zeroAllButton(), Qt::LeftButton);
        const sinew::model::Model* m = w->session()->model();
        for (const char* name : kJoints) QCOMPARE(m->dof(*m->findDof(name)).position, 0.0);
        j->postureBox()->setCurrentText("bent20");
        QTest::mouseClick(j->recallButton(), Qt::LeftButton);
        m = w->session()->model();
        for (const char* name : kJoints) {
            QCOMPARE(m->dof(*m->findDof(name)).position, 20 * kDegree);
            const int row = j->findDof(name);
            QCOMPARE(j->spinBox(row)->value(), 20.0);
            QCOMPARE(j->slider(row)->value(), 200);
        }
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'), QStringLiteral("Undo Recall Posture bent20"));
        // The posture is in the file: every DOF has it.
        const auto& d = m->dof(*m->findDof("link2rz"));
        QCOMPARE(d.postures.size(), std::size_t(1));
        QCOMPARE(d.postures[0].position, 20 * kDegree);
    }

    void lockFromJointEditor() {
        TestWindow w = openWindow();
        JointEditor* j = w->jointEditor();
        const int row = j->findDof("link3rz");
        QVERIFY(!j->lockBox(row)->isChecked());
        QTest::mouseClick(j->lockBox(row), Qt::LeftButton);
        const sinew::model::Model* m = w->session()->model();
        QVERIFY(m->dof(*m->findDof("link3rz")).locked);
        QVERIFY(j->lockBox(row)->isVisible());  // locked here: stays listed
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'), QStringLiteral("Undo Lock link3rz"));
        // Locked base DOFs are listed on request only.
        const int base = j->findDof("base1tx");
        QVERIFY(!j->spinBox(base)->isVisible());
        j->showLockedBox()->setChecked(true);
        QVERIFY(j->spinBox(base)->isVisible());
    }
};

QTEST_MAIN(EquilibrateTest)
#include "EquilibrateTest.moc"
