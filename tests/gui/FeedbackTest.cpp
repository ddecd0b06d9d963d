// Feedback synapses in the window (issue 14): the model tree edits a synapse's gain, delay
// and source (a drop-down of the model's sources), the Add menu adds one to a neuron, the
// equilibration editor's feedback table edits, adds and removes them (all undoable), the
// plots show neuron outputs against time, and F6's stability table is the CLI's.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QLineSeries>
#include <QMenu>
#include <QProcess>
#include <QPushButton>
#include <QToolButton>
#include <QRegularExpression>
#include <QScatterSeries>
#include <QValueAxis>
#include <QSignalSpy>
#include <QSortFilterProxyModel>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QTreeView>
#include <algorithm>
#include <cmath>
#include <functional>

#include "ElementDialog.h"
#include "EquilibrationEditor.h"
#include "GuiTestSupport.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "ModelBuilder.h"
#include "session/ModelSession.h"
#include "ModelTreeDock.h"
#include "ModelTreeModel.h"
#include "PlotDock.h"
#include "session/SimulationController.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/model/FeedbackPath.h"

using namespace sinew;
using namespace sinew::gui;
using namespace sinew::testing;

namespace {

const char* const kModel = "three_link_pendulum_feedback.nmcb";
const char* const kSynapse =
    "NeuromechanicFile/Neurons/Neuron[NeuronLink1A]/Synapse[dof:link1rz.position]";

const model::Neuron& neuron(const ModelSession* s, const char* name) {
    const model::Model* m = s->model();
    for (const auto& n : m->neurons)
        if (io::equalsIgnoreCase(n.name, name)) return n;
    static const model::Neuron none;
    return none;
}

int dofIndex(const model::Model& m, const char* name) {  // state order, as Signal counts
    const auto order = m.dofOrder();
    for (int i = 0; i < static_cast<int>(order.size()); ++i)
        if (io::equalsIgnoreCase(m.dof(order[i]).name, name)) return i;
    return -1;
}

QString plain(QString s) { return s.remove('&'); }

// Runs the CLI; its standard output.
QByteArray cli(const QStringList& args) {
    QProcess p;
    p.start(SINEW_CLI, args);
    if (!p.waitForFinished(120000) || p.exitCode() != 0) return {};
    return p.readAllStandardOutput();
}

// The rows of a stability table (counts and modes), as printed.
QStringList tableRows(const QString& log) {
    QStringList rows;
    static const QRegularExpression row(QStringLiteral(
        "^(\\d+ .*\\((RBM|POM|SNM|SOM|UNM|UOM)\\)|There are .*|(RBM|POM|SNM|SOM|UNM|UOM) .*)$"));
    for (const QString& line : log.split('\n'))
        if (row.match(line.trimmed()).hasMatch()) rows << line.trimmed();
    return rows;
}

// F6 in the window against `sinew equilibrate FILE [--set ...] --json` and its text.
void compareF6WithTheCli(TestWindow& w, const QStringList& sets, const char* cliFile = kModel) {
    const QString file = modelPath(cliFile);
    for (const QString& s : sets) QVERIFY(w->applyDofSetting(s));
    QStringList args{QStringLiteral("equilibrate"), file};
    for (const QString& s : sets) args << QStringLiteral("--set") << s;
    const QByteArray json = cli(args + QStringList{QStringLiteral("--json")});
    const QByteArray text = cli(args);
    QVERIFY(!json.isEmpty() && !text.isEmpty());
    const QJsonObject report = QJsonDocument::fromJson(json).object();
    const QJsonObject stability = report.value("stability").toObject();
    const QJsonArray modes = stability.value("modes").toArray();
    QVERIFY(modes.size() >= 20);

    w->log()->clear();
    QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
    QTest::keyClick(w.window.get(), Qt::Key_F6);
    QCOMPARE(plain(w->action("Undo")->text()), QStringLiteral("Undo Equilibrate"));
    const QString log = w->log()->text();
    // The table, row for row, and the method line under it.
    const QStringList expected = tableRows(QString::fromUtf8(text));
    QVERIFY(expected.size() >= 26);  // 7 counts + 20 roots at least
    QCOMPARE(tableRows(log), expected);
    QVERIFY(log.contains(stability.value("method").toString().section(';', 0, 1)));

    // The eigenvalue plot: the same roots, to the last digits.
    PlotDock* plots = w->plots();
    plots->setQuantity(PlotDock::Quantity::Eigenvalues);
    QList<QPointF> shown;
    for (QScatterSeries* s : plots->eigenvalueSeries()) shown << s->points();
    QCOMPARE(shown.size(), modes.size());
    int unstable = 0;
    for (const QJsonValue& v : modes) {
        const double re = v["re"].toDouble(), im = v["im"].toDouble();
        double nearest = 1e300;
        for (const QPointF& p : shown)
            nearest =
                std::min(nearest, std::hypot(p.x() - re, p.y() - im) / (1 + std::hypot(re, im)));
        QVERIFY2(nearest <= 1e-7, qPrintable(QString("%1 %2i: %3").arg(re).arg(im).arg(nearest)));
        unstable += re > 0;
    }
    QCOMPARE(plots->eigenvalueSeries()[1]->count(), unstable);

    // The neurons' outputs at the equilibrium are the activations the QP chose.
    EquilibrationEditor* e = w->equilibrationEditor();
    for (const QJsonValue& mu : report.value("muscles").toArray()) {
        const int row = e->findNeuron(mu["neuron"].toString());
        QVERIFY(row >= 0);
        const double out =
            e->table()->item(row, EquilibrationEditor::ActivationColumn)->text().toDouble();
        QVERIFY2(std::abs(out - mu["activation"].toDouble()) <= 5e-4,
                 qPrintable(mu["neuron"].toString()));
    }
    // And the posture holds with the loop closed.
    QVERIFY(report.value("max_acceleration_after").toDouble() < 1e-9);
    dynamics::Simulation probe(*w->session()->model());
    double worst = 0;
    worst = probe.accelerations().cwiseAbs().maxCoeff();
    QVERIFY2(worst < 1e-9, qPrintable(QString::number(worst)));
}

}  // namespace

class FeedbackTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void treeEditsGainDelayAndSource() {
        TestWindow w = openWindow(modelPath(kModel));
        ModelTreeDock* dock = w->modelTree();
        ModelTreeModel* tree = dock->treeModel();
        const QModelIndex synapse = tree->indexForPath(kSynapse);
        QVERIFY(synapse.isValid());
        const QModelIndex value = synapse.sibling(synapse.row(), ModelTreeModel::ValueColumn);
        QCOMPARE(value.data().toString(), QStringLiteral("-0.45 0.05"));

        // Gain and delay: the value, compiled, undoable.
        QVERIFY(tree->setData(value, QStringLiteral("-0.6 0.08")));
        const model::FeedbackSynapse* f = &neuron(w->session(), "NeuronLink1A").feedback[0];
        QCOMPARE(f->gain, -0.6);
        QCOMPARE(f->delay, 0.08);
        QCOMPARE(plain(w->action("Undo")->text()),
                 QStringLiteral("Undo Set Synapse dof:link1rz.position"));
        // A delay out of range is refused with the compiler's words.
        QSignalSpy refused(w->session(), &ModelSession::editRefused);
        QVERIFY(!tree->setData(value, QStringLiteral("-0.6 -1")));
        QCOMPARE(refused.size(), 1);
        QCOMPARE(neuron(w->session(), "NeuronLink1A").feedback[0].delay, 0.08);

        // The source: F2 opens a drop-down of every source the model has.
        QTreeView* view = dock->view();
        const QModelIndex shown = dock->proxyModel()->mapFromSource(synapse);
        for (QModelIndex p = shown.parent(); p.isValid(); p = p.parent()) view->expand(p);
        view->scrollTo(shown);
        view->setCurrentIndex(shown);
        view->setFocus();
        QVERIFY(!synapse.data(ModelTreeModel::ChoicesRole).toStringList().isEmpty());
        QTest::keyClick(view, Qt::Key_F2);
        auto* combo = view->findChild<QComboBox*>();
        QVERIFY(combo);
        const model::Model* m = w->session()->model();
        const auto sources = model::feedbackSources(*m);
        QCOMPARE(combo->count(), static_cast<int>(sources.size()));
        // 9 DOFs x 2, 10 muscles x 5, 10 neurons: every kind the issue names.
        QCOMPARE(combo->count(), 9 * 2 + 10 * 5 + 10);
        for (const char* s :
             {"dof:link2rz.velocity", "muscle:MuscleLink1A.length", "muscle:MuscleLink1A.velocity",
              "muscle:MuscleLink1A.fiber_length", "muscle:MuscleLink1A.force",
              "muscle:MuscleLink1A.activation", "neuron:NeuronLink1B.output"})
            QVERIFY2(combo->findText(QString::fromLatin1(s)) >= 0, s);
        QCOMPARE(combo->currentText(), QStringLiteral("dof:link1rz.position"));
        const int i = combo->findText("dof:link2rz.position");
        combo->setCurrentIndex(i);
        emit combo->activated(i);
        QTRY_VERIFY(!tree->indexForPath(kSynapse).isValid());
        m = w->session()->model();
        f = &neuron(w->session(), "NeuronLink1A").feedback[0];
        QVERIFY(f->source ==
                (model::Signal{model::SignalKind::DofPosition, dofIndex(*m, "link2rz")}));
        QCOMPARE(f->gain, -0.6);  // the rest kept
        QCOMPARE(plain(w->action("Undo")->text()),
                 QStringLiteral("Undo Set Synapse source of NeuronLink1A to dof:link2rz.position"));
        // A source that names nothing is refused with the closest valid name.
        const QModelIndex moved = tree->indexForPath(
            "NeuromechanicFile/Neurons/Neuron[NeuronLink1A]/Synapse[dof:link2rz.position]");
        QVERIFY(moved.isValid());
        QVERIFY(!tree->setData(moved, QStringLiteral("dof:link2rx.position")));
        QCOMPARE(refused.size(), 2);
        QVERIFY2(refused.last().at(1).toString().contains("link2rz"),
                 qPrintable(refused.last().at(1).toString()));
        // Neuromechanic's spelling of the same source is no change.
        const int steps = w->session()->undoStack()->count();
        QVERIFY(tree->setData(moved,
                              QStringLiteral(".^^.NeuromechanicFile.Bodies.RigidBody['Name=link2']"
                                             ".DegreeOfFreedom['Name=link2rz'].State")));
        QCOMPARE(w->session()->undoStack()->count(), steps);

        // Undo twice: the file's synapse again.
        w->action("Undo")->trigger();
        w->action("Undo")->trigger();
        f = &neuron(w->session(), "NeuronLink1A").feedback[0];
        QCOMPARE(f->gain, -0.45);
        QCOMPARE(f->delay, 0.05);
        QVERIFY(f->source == (model::Signal{model::SignalKind::DofPosition,
                                            dofIndex(*w->session()->model(), "link1rz")}));
        QVERIFY(!w->session()->isModified());
        // A double-click on the row opens the drop-down too (a synapse has no children to
        // expand), and choosing its own source changes nothing.
        const QModelIndex again = dock->proxyModel()->mapFromSource(tree->indexForPath(kSynapse));
        view->scrollTo(again);
        // (A double click is a press and release, then the double-click press and a release.)
        const QPoint at = view->visualRect(again).center();
        QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, at);
        QTest::mouseDClick(view->viewport(), Qt::LeftButton, {}, at);
        combo = qobject_cast<QComboBox*>(view->indexWidget(again));
        QVERIFY(combo);
        QCOMPARE(combo->currentText(), QStringLiteral("dof:link1rz.position"));
        const int stepsNow = w->session()->undoStack()->count();
        emit combo->activated(combo->currentIndex());
        QCOMPARE(w->session()->undoStack()->count(), stepsNow);
        // Other rows still rename as text.
        QVERIFY(tree->data(tree->indexForObject("link1"), ModelTreeModel::ChoicesRole)
                    .toStringList()
                    .isEmpty());
    }

    void addMenuAddsASynapseAndDeleteRemovesIt() {
        TestWindow w = openWindow(modelPath(kModel));
        QVERIFY(w->modelTree()->selectPath("NeuromechanicFile/Neurons/Neuron[NeuronLink12A]"));
        QTimer::singleShot(0, this, [] {
            auto* d = qobject_cast<ElementDialog*>(QApplication::activeModalWidget());
            if (!d) return;
            QCOMPARE(d->text("neuron"), QStringLiteral("NeuronLink12A"));  // the selected one
            qobject_cast<QComboBox*>(d->field("source"))
                ->setCurrentText("neuron:NeuronLink1A.output");
            qobject_cast<QLineEdit*>(d->field("gain"))->setText("0.2");
            qobject_cast<QLineEdit*>(d->field("delay"))->setText("soon");
            d->accept();  // refused: says why, stays open
            QVERIFY(d->isVisible());
            QVERIFY(d->problem().contains("Delay (s) takes one number"));
            qobject_cast<QLineEdit*>(d->field("delay"))->setText("0.03");
            d->accept();
        });
        QAction* add = w->action("AddFeedbackSynapse");
        QVERIFY(add && add->isEnabled());
        add->trigger();
        const model::Model* m = w->session()->model();
        const model::Neuron& n = neuron(w->session(), "NeuronLink12A");
        QCOMPARE(n.feedback.size(), std::size_t(1));
        QVERIFY(n.feedback[0].source ==
                (model::Signal{model::SignalKind::NeuronOutput, m->findNeuron("NeuronLink1A")}));
        QCOMPARE(n.feedback[0].gain, 0.2);
        QCOMPARE(n.feedback[0].delay, 0.03);
        QCOMPARE(plain(w->action("Undo")->text()),
                 QStringLiteral("Undo Add Synapse neuron:NeuronLink1A.output to NeuronLink12A"));
        // In the tree, deletable like any element.
        const QString path =
            "NeuromechanicFile/Neurons/Neuron[NeuronLink12A]/Synapse[neuron:NeuronLink1A.output]";
        QVERIFY(w->modelTree()->selectPath(path));
        QAction* del = w->builder()->deleteAction();
        QVERIFY(del->isEnabled());
        del->trigger();
        QCOMPARE(neuron(w->session(), "NeuronLink12A").feedback.size(), std::size_t(0));
        QCOMPARE(neuron(w->session(), "NeuronLink12A").synapse, 0.11);  // the constant one stays
        w->action("Undo")->trigger();
        QCOMPARE(neuron(w->session(), "NeuronLink12A").feedback.size(), std::size_t(1));
        w->action("Undo")->trigger();
        QCOMPARE(neuron(w->session(), "NeuronLink12A").feedback.size(), std::size_t(0));
        QVERIFY(!w->session()->isModified());
        // The neuron's context menu offers it too.
        const QModelIndex neuronRow = w->modelTree()->treeModel()->indexForPath(
            "NeuromechanicFile/Neurons/Neuron[NeuronLink2B]");
        QMenu* menu = w->builder()->contextMenu(neuronRow, w.window.get());
        QStringList texts;
        for (QAction* a : menu->actions()) texts << a->text();
        delete menu;
        QVERIFY2(texts.contains("Add Feedback Synapse to NeuronLink2B…"),
                 qPrintable(texts.join('|')));
    }

    void feedbackTableEditsAddsAndRemoves() {
        TestWindow w = openWindow(modelPath(kModel));
        EquilibrationEditor* e = w->equilibrationEditor();
        QTableWidget* t = e->feedbackTable();
        QCOMPARE(t->rowCount(), 12);  // six neurons, two synapses each
        QCOMPARE(e->tabs()->tabText(1), QStringLiteral("Feedback (12)"));
        QVERIFY(!e->removeFeedbackButton()->isEnabled());  // on the Neurons page
        e->tabs()->setCurrentWidget(t);
        QVERIFY(e->removeFeedbackButton()->isEnabled());
        const int row = e->findFeedback("NeuronLink2B", 1);
        QVERIFY(row >= 0);
        QCOMPARE(t->item(row, EquilibrationEditor::FeedbackNeuronColumn)->text(),
                 QStringLiteral("NeuronLink2B"));
        QCOMPARE(t->item(row, EquilibrationEditor::SourceColumn)->text(),
                 QStringLiteral("dof:link2rz.velocity"));
        QCOMPARE(t->item(row, EquilibrationEditor::GainColumn)->text(), QStringLiteral("0.006"));
        QCOMPARE(t->item(row, EquilibrationEditor::DelayColumn)->text(), QStringLiteral("0.05"));

        // Typing a gain.
        t->item(row, EquilibrationEditor::GainColumn)->setText("0.02");
        QCOMPARE(neuron(w->session(), "NeuronLink2B").feedback[1].gain, 0.02);
        QCOMPARE(plain(w->action("Undo")->text()),
                 QStringLiteral("Undo Set feedback gain of NeuronLink2B"));
        // Every delay at once: select the column, type one.
        t->clearSelection();
        for (int r = 0; r < t->rowCount(); ++r)
            t->item(r, EquilibrationEditor::DelayColumn)->setSelected(true);
        t->item(0, EquilibrationEditor::DelayColumn)->setText("0.1");
        for (const auto& n : w->session()->model()->neurons)
            for (const auto& f : n.feedback) QCOMPARE(f.delay, 0.1);
        QCOMPARE(plain(w->action("Undo")->text()),
                 QStringLiteral("Undo Set feedback delay of 12 synapses"));
        QCOMPARE(w->session()->undoStack()->count(), 2);
        t->clearSelection();
        // A word is not a number: refused aloud, the Document's value back.
        QSignalSpy refused(w->session(), &ModelSession::editRefused);
        t->item(row, EquilibrationEditor::GainColumn)->setText("strong");
        QCOMPARE(refused.size(), 1);
        QCOMPARE(t->item(row, EquilibrationEditor::GainColumn)->text(), QStringLiteral("0.02"));
        // A negative delay: the compiler's range.
        QVERIFY(!e->setFeedback(row, EquilibrationEditor::DelayColumn, "-0.1"));
        QCOMPARE(refused.size(), 2);

        // The source from its drop-down (the table's delegate).
        const QModelIndex source = t->model()->index(row, EquilibrationEditor::SourceColumn);
        t->setCurrentIndex(source);
        t->edit(source);
        auto* combo = t->findChild<QComboBox*>();
        QVERIFY(combo);
        QCOMPARE(combo->count(),
                 static_cast<int>(model::feedbackSources(*w->session()->model()).size()));
        QCOMPARE(combo->currentText(), QStringLiteral("dof:link2rz.velocity"));
        const int i = combo->findText("muscle:MuscleLink2B.fiber_length");
        combo->setCurrentIndex(i);
        emit combo->activated(i);
        QTRY_COMPARE(neuron(w->session(), "NeuronLink2B").feedback[1].source.kind,
                     model::SignalKind::MuscleFiberLength);
        QCOMPARE(neuron(w->session(), "NeuronLink2B").feedback[1].source.index,
                 w->session()->model()->findMuscle("MuscleLink2B"));
        QCOMPARE(t->item(row, EquilibrationEditor::SourceColumn)->text(),
                 QStringLiteral("muscle:MuscleLink2B.fiber_length"));
        // The neuron: the synapse moves to another one.
        QVERIFY(e->setFeedback(row, EquilibrationEditor::FeedbackNeuronColumn, "NeuronLink23A"));
        QCOMPARE(neuron(w->session(), "NeuronLink2B").feedback.size(), std::size_t(1));
        QCOMPARE(neuron(w->session(), "NeuronLink23A").feedback.size(), std::size_t(1));
        QCOMPARE(neuron(w->session(), "NeuronLink23A").feedback[0].gain, 0.02);
        QCOMPARE(t->rowCount(), 12);

        // Add: onto the current row's neuron, gain 0, 50 ms; Remove: the selected rows.
        t->setCurrentCell(e->findFeedback("NeuronLink3A", 0), EquilibrationEditor::GainColumn);
        QTest::mouseClick(e->addFeedbackButton(), Qt::LeftButton);
        QCOMPARE(t->rowCount(), 13);
        const model::Neuron& n3 = neuron(w->session(), "NeuronLink3A");
        QCOMPARE(n3.feedback.size(), std::size_t(3));
        QCOMPARE(n3.feedback[2].gain, 0.0);
        QCOMPARE(n3.feedback[2].delay, 0.05);
        QCOMPARE(t->currentRow(), e->findFeedback("NeuronLink3A", 2));
        t->clearSelection();
        t->selectRow(e->findFeedback("NeuronLink1A", 0));
        t->item(e->findFeedback("NeuronLink1B", 1), 0)->setSelected(true);
        QTest::mouseClick(e->removeFeedbackButton(), Qt::LeftButton);
        QCOMPARE(t->rowCount(), 11);
        QCOMPARE(neuron(w->session(), "NeuronLink1A").feedback.size(), std::size_t(1));
        QCOMPARE(neuron(w->session(), "NeuronLink1A").feedback[0].source.kind,
                 model::SignalKind::DofVelocity);
        QCOMPARE(neuron(w->session(), "NeuronLink1B").feedback.size(), std::size_t(1));
        QCOMPARE(neuron(w->session(), "NeuronLink1B").feedback[0].source.kind,
                 model::SignalKind::DofPosition);
        QCOMPARE(plain(w->action("Undo")->text()),
                 QStringLiteral("Undo Remove 2 feedback synapses"));

        // Each was one undo step: back to the file.
        while (w->session()->undoStack()->canUndo()) w->action("Undo")->trigger();
        QCOMPARE(t->rowCount(), 12);
        QCOMPARE(
            t->item(e->findFeedback("NeuronLink2B", 1), EquilibrationEditor::GainColumn)->text(),
            QStringLiteral("0.006"));
        QVERIFY(!w->session()->isModified());
        // The tutorial's model has none: an empty table, and Add makes the first.
        QVERIFY(w->openFile(modelPath()));
        QCOMPARE(t->rowCount(), 0);
        QVERIFY(e->addFeedback("NeuronLink1A"));
        QCOMPARE(t->rowCount(), 1);
        QCOMPARE(t->item(0, EquilibrationEditor::SourceColumn)->text(),
                 QStringLiteral("dof:link1rz.position"));  // the first unlocked joint
        QVERIFY(e->tabs()->currentWidget() == t);
    }

    void plotsShowNeuronOutputsAgainstTime() {
        TestWindow w = openWindow(modelPath(kModel));
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(s));
        QVERIFY(w->equilibrate());
        QVERIFY(w->applyDofSetting("link1rz=21deg"));  // a push
        // An interneuron that drives no muscle, reading NeuronLink1A 10 ms late: plotted too.
        model::NeuronSpec inter;
        inter.name = "Interneuron";
        inter.synapse = 0;
        QVERIFY(w->builder()->addNeuron(inter));
        QVERIFY(w->builder()->addFeedbackSynapse("Interneuron",
                                                 {"neuron:NeuronLink1A.output", 1.0, 0.01}));
        PlotDock* plots = w->plots();
        plots->quantityBox()->setCurrentIndex(4);
        QCOMPARE(plots->quantity(), PlotDock::Quantity::Outputs);
        QCOMPARE(plots->quantityBox()->currentText(), QStringLiteral("Neuron outputs"));
        const model::Model* m = w->session()->model();
        QCOMPARE(plots->curves().size(), static_cast<int>(m->neurons.size()));
        const int k = m->findNeuron("NeuronLink1A");
        QCOMPARE(plots->curves()[k]->name(), QStringLiteral("NeuronLink1A"));

        w->durationBox()->setValue(0.3);
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(w->simulation()->state(), SimulationController::State::Finished,
                                  120000);
        const auto& samples = w->simulation()->samples();
        QCOMPARE(samples.size(), std::size_t(31));
        QLineSeries* curve = plots->curves()[k];
        QCOMPARE(curve->count(), 31);
        const int j = m->findNeuron("Interneuron");
        QCOMPARE(plots->curves()[j]->name(), QStringLiteral("Interneuron"));
        QCOMPARE(plots->curves()[j]->count(), 31);
        for (int i = 0; i < 31; ++i) {
            QCOMPARE(curve->at(i).x(), samples[i].time);
            QCOMPARE(curve->at(i).y(), samples[i].outputs[k]);
            QCOMPARE(plots->curves()[j]->at(i).y(), samples[i].outputs[j]);
        }
        // The interneuron follows NeuronLink1A's output 10 ms late (it is 0 until then). The
        // two agree to the integrator's accuracy (1e-6), not to rounding: a sample inside a
        // step is Dormand-Prince's interpolant, the delayed value the delay line's
        // interpolation between step ends (measured: 1.7e-6).
        double lag = 0;
        for (int i = 1; i < 31; ++i)
            lag = std::max(lag, std::abs(samples[i].outputs[j] - samples[i - 1].outputs[k]));
        QVERIFY2(lag < 1e-5, qPrintable(QString::number(lag)));
        QCOMPARE(samples[0].outputs[j], samples[0].outputs[k]);  // the history before t = 0
        // At t = 0 the delayed angle is the initial one (history held): the output is the
        // constant synapse plus both gains times the initial state, within OutputBounds.
        const model::Neuron& n = m->neurons[k];
        const double theta = 21 * M_PI / 180;
        double input = n.synapse;
        for (const auto& f : n.feedback)
            input += f.gain * (f.source.kind == model::SignalKind::DofPosition ? theta : 0.0);
        QVERIFY(std::abs(curve->at(0).y() - std::clamp(input, n.outputLower, n.outputUpper)) <
                1e-9);
        // The reflex: the flexor's output moves as the joint does, the bi-articular
        // neurons (constant synapses only) stay put.
        double lo = 1e9, hi = -1e9, loC = 1e9, hiC = -1e9;
        const int c = m->findNeuron("NeuronLink12A");
        for (const auto& s : samples) {
            lo = std::min(lo, s.outputs[k]), hi = std::max(hi, s.outputs[k]);
            loC = std::min(loC, s.outputs[c]), hiC = std::max(hiC, s.outputs[c]);
        }
        QVERIFY2(hi - lo > 1e-3, qPrintable(QString("%1 %2").arg(lo).arg(hi)));
        QVERIFY(hiC - loC < 1e-12);
        QCOMPARE(plots->verticalAxis()->titleText(), QStringLiteral("neuron output"));
        // A reset keeps the run as the dashed overlay of the same neurons.
        w->action("Reset")->trigger();
        QVERIFY(plots->overlays().size() >= static_cast<int>(m->neurons.size()));
    }

    void f6AndTheStabilityTableAsTheCliSays() {
        {
            TestWindow w = openWindow(modelPath(kModel));
            compareF6WithTheCli(w, {});  // upright, as shipped: unstable
        }
        TestWindow w = openWindow(modelPath(kModel));
        // The user guide's sequel: 20 degrees per joint, stable with 50 ms.
        compareF6WithTheCli(w, {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"});
        QCOMPARE(w->plots()->eigenvalueSeries()[1]->count(), 0);
        QVERIFY(w->log()->text().contains("0 UNstable oscillatory pairs"));
        // Every delay raised to 150 ms in the feedback table, F6 again: the long-delay
        // variant's table, with its three unstable pairs.
        EquilibrationEditor* e = w->equilibrationEditor();
        QTableWidget* t = e->feedbackTable();
        t->clearSelection();
        for (int r = 0; r < t->rowCount(); ++r)
            t->item(r, EquilibrationEditor::DelayColumn)->setSelected(true);
        QVERIFY(e->setFeedback(0, EquilibrationEditor::DelayColumn, "0.15"));
        compareF6WithTheCli(w, {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"},
                            "three_link_pendulum_feedback_long_delay.nmcb");
        QVERIFY(w->log()->text().contains("3 UNstable oscillatory pairs"));
    }
};

QTEST_MAIN(FeedbackTest)
#include "FeedbackTest.moc"
