// Degrees of Freedom -> Equilibrate while dragging, in the real window: a drag ends with the
// Document equilibrated at its last posture (as F6 there would leave it) in one undo step,
// bursts are coalesced on the worker and the last posture wins, and nothing is equilibrated
// with the box unticked. The box is kept in the preferences file.
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSlider>
#include <QStatusBar>
#include <QTableWidget>
#include <QTest>
#include <chrono>
#include <cmath>
#include <thread>

#include "EquilibrationEditor.h"
#include "GuiTestSupport.h"
#include "JointEditor.h"
#include "LiveEquilibrator.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "PreferencesStore.h"
#include "ViewportWidget.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/io/Document.h"
#include "sinew/render/RenderPreferences.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;

std::vector<double> synapses(const sinew::model::Model& m) {
    std::vector<double> s;
    for (const auto& n : m.neurons) s.push_back(n.synapse);
    return s;
}

double dofDegrees(MainWindow* w, const char* name) {
    const sinew::model::Model* m = w->session()->model();
    return m->dof(*m->findDof(name)).position / kDegree;
}

std::string documentText(MainWindow* w) { return w->session()->document()->toString(); }

// The tutorial's posture, 20 degrees per joint, set before the box is ticked.
void setTutorialPosture(TestWindow& w) {
    for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
        QVERIFY(w->applyDofSetting(s));
}

bool waitIdle(LiveEquilibrator* live) {
    return QTest::qWaitFor([live] { return live->idle(); }, 30000);
}

// The synapses F6 writes at the current posture, through the window's own F6, then undone
// when it made a step (so the Document and the undo index are as they were).
std::vector<double> f6Synapses(TestWindow& w) {
    QUndoStack* undo = w->session()->undoStack();
    const int index = undo->index();
    if (!w->equilibrate()) return {};
    const std::vector<double> s = synapses(*w->session()->model());
    if (undo->index() > index) undo->undo();
    return s;
}

bool near(const std::vector<double>& a, const std::vector<double>& b, double tolerance) {
    if (a.size() != b.size() || a.empty()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!(std::abs(a[i] - b[i]) <= tolerance)) return false;
    return true;
}

QString join(const std::vector<double>& v) {
    QStringList parts;
    for (double x : v) parts << QString::number(x, 'g', 10);
    return parts.join(' ');
}

}  // namespace

class LiveEquilibrationTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void dragEndsEquilibratedAtTheLastPostureInOneUndoStep() {
        TestWindow w = openWindow();
        setTutorialPosture(w);
        JointEditor* j = w->jointEditor();
        LiveEquilibrator* live = w->liveEquilibrator();
        QCheckBox* box = j->liveEquilibrationBox();
        QVERIFY(box->isVisible());
        QVERIFY(!box->isChecked());  // off by default
        box->setChecked(true);
        QVERIFY(live->isEnabled());

        QVERIFY(waitSettled(w->viewport()));
        const quint64 framesBefore = w->viewport()->frameCount();
        const std::string before = documentText(w.window.get());
        const std::vector<double> synapsesBefore = synapses(*w->session()->model());
        QUndoStack* undo = w->session()->undoStack();
        const int steps = undo->index();

        // A real Shift+drag of link2rz's slider in several steps, with time for the worker
        // between some of them (as a hand gives it) and none between others.
        const int row = j->findDof("link2rz");
        QSlider* slider = j->slider(row);
        const QPoint handle(slider->width() / 2, slider->height() / 2);
        QTest::mousePress(slider, Qt::LeftButton, Qt::ShiftModifier, handle);
        for (int step = 1; step <= 6; ++step) {
            QTest::mouseMove(slider, handle + QPoint(5 * step, 0));
            if (step % 2) QTest::qWait(30);
        }
        QTest::mouseRelease(slider, Qt::LeftButton, Qt::ShiftModifier, handle + QPoint(30, 0));
        QVERIFY(waitIdle(live));
        const double last = dofDegrees(w.window.get(), "link2rz");
        QVERIFY2(last > 20.5, qPrintable(QStringLiteral("link2rz at %1 degrees").arg(last)));
        QVERIFY(live->requestCount() >= 2);
        QVERIFY(live->appliedCount() >= 1);

        // One drag, one undo step, holding the posture and the equilibrium together.
        QCOMPARE(undo->index(), steps + 1);
        const std::vector<double> liveSynapses = synapses(*w->session()->model());
        QVERIFY(!near(liveSynapses, synapsesBefore, 1e-6));
        // The status bar's line, and the views that read the Document: the table's outputs
        // and the activations the muscles are coloured by.
        const QString line = w->statusBar()->currentMessage();
        QVERIFY2(line.startsWith(QStringLiteral("Equilibrated: f = ")) &&
                     line.contains(QStringLiteral("max Re λ = ")),
                 qPrintable(line));
        QCOMPARE(line, live->summary());
        QTableWidget* table = w->equilibrationEditor()->table();
        const sinew::model::Model* m = w->session()->model();
        for (int r = 0; r < table->rowCount(); ++r)
            QCOMPARE(table->item(r, EquilibrationEditor::ActivationColumn)->text(),
                     QString::number(m->neurons[r].synapse, 'f', 3));
        for (const auto& muscle : w->session()->snapshot().muscles) {
            const auto mi = std::find_if(m->muscles.begin(), m->muscles.end(),
                                         [&](const auto& x) { return x.name == muscle.name; });
            QVERIFY(mi != m->muscles.end());
            QVERIFY(std::abs(muscle.activation - m->neurons[mi->neuron].synapse) < 1e-12);
        }

        // The view drew the drag (frames held for an equilibrium are let go) and settles
        // at full quality on the equilibrated posture.
        QVERIFY(waitSettled(w->viewport()));
        QVERIFY(w->viewport()->frameCount() > framesBefore);
        // The same activations as F6 at that posture, run directly.
        const std::vector<double> direct = f6Synapses(w);
        QVERIFY2(near(liveSynapses, direct, 1e-9),
                 qPrintable(join(liveSynapses) + " against F6's " + join(direct)));
        QCOMPARE(undo->index(), steps + 1);

        // One Undo takes the whole drag back, byte for byte.
        undo->undo();
        QVERIFY(documentText(w.window.get()) == before);
        QCOMPARE(dofDegrees(w.window.get(), "link2rz"), 20.0);
        // No dialog was shown while dragging.
        QVERIFY(w.prompts->errors.isEmpty());
    }

    void burstIsCoalescedAndTheLastPostureWins() {
        TestWindow w = openWindow();
        setTutorialPosture(w);
        JointEditor* j = w->jointEditor();
        LiveEquilibrator* live = w->liveEquilibrator();
        j->liveEquilibrationBox()->setChecked(true);
        QDoubleSpinBox* spin = j->spinBox(j->findDof("link1rz"));
        QUndoStack* undo = w->session()->undoStack();
        const int steps = undo->index();
        const std::vector<double> synapsesBefore = synapses(*w->session()->model());

        // Eight spin-box changes while the worker is held: they queue up in its one slot.
        live->holdWorker(true);
        const quint64 requested = live->requestCount(), computed = live->computedCount();
        std::string beforeLast;
        for (int k = 1; k <= 8; ++k) {
            if (k == 8) beforeLast = documentText(w.window.get());
            spin->setValue(20 + 2 * k);
        }
        QCOMPARE(live->requestCount() - requested, quint64(8));
        live->holdWorker(false);
        QVERIFY(waitIdle(live));
        // Fewer equilibria than changes: one, for the last posture.
        QCOMPARE(live->computedCount() - computed, quint64(1));
        QCOMPARE(dofDegrees(w.window.get(), "link1rz"), 36.0);
        const std::vector<double> liveSynapses = synapses(*w->session()->model());
        QVERIFY(!near(liveSynapses, synapsesBefore, 1e-6));
        QVERIFY(near(liveSynapses, f6Synapses(w), 1e-9));
        // Each spin-box change is its own step; the last one holds the equilibrium as well.
        QCOMPARE(undo->index(), steps + 8);
        undo->undo();
        QVERIFY(documentText(w.window.get()) == beforeLast);
        QVERIFY(near(synapses(*w->session()->model()), synapsesBefore, 0));
        undo->redo();

        // An unheld burst (the slider's arrow keys, 0.1 degree each, as fast as the window
        // takes them): the worker keeps up as it can, and the last posture still wins.
        QSlider* slider = j->slider(j->findDof("link3rz"));
        slider->setFocus();
        const quint64 requested2 = live->requestCount(), computed2 = live->computedCount();
        for (int k = 0; k < 12; ++k) QTest::keyClick(slider, Qt::Key_Right);
        QVERIFY(waitIdle(live));
        QCOMPARE(live->requestCount() - requested2, quint64(12));
        QVERIFY(live->computedCount() - computed2 >= 1);
        QVERIFY(live->computedCount() - computed2 <= 12);
        QVERIFY(std::abs(dofDegrees(w.window.get(), "link3rz") - 21.2) < 1e-9);
        QVERIFY(near(synapses(*w->session()->model()), f6Synapses(w), 1e-9));

        // Zero All is a posture edit of the dock too.
        const int zeroStep = undo->index();
        j->zeroAll();
        QVERIFY(waitIdle(live));
        QCOMPARE(dofDegrees(w.window.get(), "link1rz"), 0.0);
        QCOMPARE(undo->index(), zeroStep + 1);
        QVERIFY(near(synapses(*w->session()->model()), f6Synapses(w), 1e-9));
    }

    void uncheckedNothingIsEquilibrated() {
        TestWindow w = openWindow();
        setTutorialPosture(w);
        JointEditor* j = w->jointEditor();
        LiveEquilibrator* live = w->liveEquilibrator();
        QVERIFY(!j->liveEquilibrationBox()->isChecked());
        const std::vector<double> synapsesBefore = synapses(*w->session()->model());
        QSlider* slider = j->slider(j->findDof("link1rz"));
        const QPoint handle(slider->width() / 2, slider->height() / 2);
        QTest::mousePress(slider, Qt::LeftButton, Qt::ShiftModifier, handle);
        for (int step = 1; step <= 4; ++step)
            QTest::mouseMove(slider, handle + QPoint(30 * step, 0));
        QTest::mouseRelease(slider, Qt::LeftButton, Qt::ShiftModifier, handle + QPoint(120, 0));
        j->spinBox(j->findDof("link2rz"))->setValue(30);
        QTest::qWait(100);
        QVERIFY(dofDegrees(w.window.get(), "link1rz") > 20);
        QCOMPARE(live->requestCount(), quint64(0));
        QCOMPARE(live->computedCount(), quint64(0));
        QVERIFY(near(synapses(*w->session()->model()), synapsesBefore, 0));
        QVERIFY(!w->statusBar()->currentMessage().startsWith(QStringLiteral("Equilibrated")));
    }

    void infeasiblePostureSaysSoInTheStatusBarOnly() {
        TestWindow w = openWindow();
        setTutorialPosture(w);
        // Muscles far too weak to hold any posture but upright.
        QVERIFY(w->session()->applyEdit(QStringLiteral("Weaken"), [](sinew::io::Document& doc) {
            for (auto* muscles : sinew::io::children(doc.root(), "Muscles"))
                for (auto* muscle : sinew::io::children(muscles, "Muscle"))
                    sinew::io::setText(sinew::io::firstChild(muscle, "MaxForce"), "0.01");
            return true;
        }));
        JointEditor* j = w->jointEditor();
        LiveEquilibrator* live = w->liveEquilibrator();
        j->liveEquilibrationBox()->setChecked(true);
        const std::vector<double> synapsesBefore = synapses(*w->session()->model());
        const int steps = w->session()->undoStack()->index();
        j->spinBox(j->findDof("link1rz"))->setValue(25);
        QVERIFY(waitIdle(live));
        QCOMPARE(live->appliedCount(), quint64(1));
        const QString line = w->statusBar()->currentMessage();
        QVERIFY2(line.startsWith(QStringLiteral("Not equilibrated. Infeasible")), qPrintable(line));
        QVERIFY(w.prompts->errors.isEmpty());  // no dialog in the middle of a drag
        QVERIFY(near(synapses(*w->session()->model()), synapsesBefore, 0));
        QCOMPARE(w->session()->undoStack()->index(), steps + 1);  // the posture alone
    }

    void pendingWorkSurvivesOffCloseAndQuit() {
        TestWindow w = openWindow();
        setTutorialPosture(w);
        JointEditor* j = w->jointEditor();
        LiveEquilibrator* live = w->liveEquilibrator();
        QDoubleSpinBox* spin = j->spinBox(j->findDof("link1rz"));
        const std::vector<double> synapsesBefore = synapses(*w->session()->model());

        // Turned off with a request waiting: nothing is written, the worker is joined.
        j->liveEquilibrationBox()->setChecked(true);
        live->holdWorker(true);
        spin->setValue(24);
        QVERIFY(!live->idle());
        j->liveEquilibrationBox()->setChecked(false);
        QVERIFY(!live->isEnabled());
        live->holdWorker(false);
        QTest::qWait(100);
        QVERIFY(live->idle());
        QVERIFY(near(synapses(*w->session()->model()), synapsesBefore, 0));

        // A result on its way (computed, not yet delivered: no events are processed while
        // waiting for it) when the model is closed is dropped.
        j->liveEquilibrationBox()->setChecked(true);
        spin->setValue(26);
        for (int waited = 0; live->computedCount() < 1 && waited < 30000; ++waited)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        QCOMPARE(live->computedCount(), quint64(1));
        QVERIFY(!live->idle());  // its result is queued for the GUI thread
        const quint64 dropped = live->droppedCount();
        QVERIFY(w->closeModel());
        QVERIFY(waitIdle(live));
        QCOMPARE(live->droppedCount(), dropped + 1);
        QCOMPARE(live->appliedCount(), quint64(0));
        QVERIFY(!w->session()->hasModel());
        // Posture edits of another model still work after.
        QVERIFY(w->openFile(modelPath()));
        setTutorialPosture(w);
        j->spinBox(j->findDof("link1rz"))->setValue(22);
        QVERIFY(waitIdle(live));
        QVERIFY(w->statusBar()->currentMessage().startsWith(QStringLiteral("Equilibrated")));

        // Quitting with work in progress: the window goes, the worker is joined.
        j->spinBox(j->findDof("link1rz"))->setValue(23);
        j->spinBox(j->findDof("link1rz"))->setValue(24);
        w.window.reset();
    }

    void checkBoxIsKeptInThePreferences() {
        const QString path = QString::fromLocal8Bit(qgetenv("SINEW_PREFERENCES"));
        {
            TestWindow w = openWindow();
            QVERIFY(!w->jointEditor()->liveEquilibrationBox()->isChecked());
            // A rendering preference saved first: the box must not lose it.
            sinew::render::RenderPreferences p = w->preferences()->preferences();
            p.highForceSaturation = 40;
            w->preferences()->setPreferences(p);
            QVERIFY(w->preferences()->save());
            w->jointEditor()->liveEquilibrationBox()->setChecked(true);
        }
        QFile file(path);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject json = QJsonDocument::fromJson(file.readAll()).object();
        QCOMPARE(json.value("Gui").toObject().value("EquilibrateWhileDragging").toBool(), true);
        std::string error;
        const auto loaded = sinew::render::loadPreferences(path.toStdString(), &error);
        QVERIFY2(error.empty(), error.c_str());  // `sinew render` reads the file as before
        QCOMPARE(loaded.highForceSaturation, 40.0);
        {
            TestWindow w = openWindow();
            QVERIFY(w->jointEditor()->liveEquilibrationBox()->isChecked());
            QVERIFY(w->liveEquilibrator()->isEnabled());
            w->jointEditor()->liveEquilibrationBox()->setChecked(false);
        }
        TestWindow w = openWindow();
        QVERIFY(!w->jointEditor()->liveEquilibrationBox()->isChecked());
        QVERIFY(!w->liveEquilibrator()->isEnabled());
    }
};

QTEST_MAIN(LiveEquilibrationTest)
#include "LiveEquilibrationTest.moc"
