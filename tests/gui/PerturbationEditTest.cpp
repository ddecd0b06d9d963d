// Perturbations in the window (issue 15's GUI part): the model tree shows each one with its
// shapes, whose type is a drop-down and whose rows are a table; Add -> Perturbation, the
// context menu and Delete add and remove perturbations and shapes; a run records the edited
// shape (`<name>_value`), the Plots dock draws it against time with the runs before it; every
// edit is one undo step, refused with the compiler's words when it would not compile.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QLineSeries>
#include <QMenu>
#include <QPushButton>
#include <QSignalSpy>
#include <QSortFilterProxyModel>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QTreeView>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "ElementDialog.h"
#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "ModelBuilder.h"
#include "session/ModelSession.h"
#include "ModelTreeDock.h"
#include "ModelTreeModel.h"
#include "PlotDock.h"
#include "ShapeRowsDialog.h"
#include "session/SimulationController.h"
#include "sinew/dynamics/Recording.h"
#include "sinew/model/Perturbation.h"

using namespace sinew;
using namespace sinew::gui;
using namespace sinew::testing;

namespace {

const char* const kPushModel = "three_link_pendulum_push.nmcb";
const QString kPush =
    QStringLiteral("NeuromechanicFile/Environment/Perturbations/Perturbation[push]");
const QString kPlatform =
    QStringLiteral("NeuromechanicFile/Environment/Perturbations/Perturbation[platform]");

QString plain(QString s) { return s.remove('&'); }

const model::Perturbation* perturbation(const ModelSession* s, const char* name) {
    const model::Model* m = s->model();
    const int i = m ? m->findPerturbation(name) : -1;
    return i >= 0 ? &m->perturbations[i] : nullptr;
}

// The index-th ShapeParameters row under a perturbation's row (source model).
QModelIndex shapeRow(ModelTreeModel* tree, const QModelIndex& perturbation, int index) {
    for (int r = 0; r < tree->rowCount(perturbation); ++r) {
        const QModelIndex c = tree->index(r, 0, perturbation);
        if (c.data(ModelTreeModel::TagRole).toString() == QLatin1String("ShapeParameters") &&
            index-- == 0)
            return c;
    }
    return {};
}

// Makes a source-model index the tree view's current one (its ancestors expanded).
void makeCurrent(ModelTreeDock* dock, const QModelIndex& source) {
    const QModelIndex shown = dock->proxyModel()->mapFromSource(source);
    for (QModelIndex p = shown.parent(); p.isValid(); p = p.parent()) dock->view()->expand(p);
    dock->view()->scrollTo(shown);
    dock->view()->setCurrentIndex(shown);
    dock->view()->setFocus();
}

void runFor(TestWindow& w, double seconds) {
    w->action("RealTime")->setChecked(false);
    w->durationBox()->setValue(seconds);
    w->action("Run")->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(w->simulation()->state(), SimulationController::State::Finished,
                              120000);
}

double maxY(const QLineSeries* s) {
    double y = -1e300;
    for (const QPointF& p : s->points()) y = std::max(y, p.y());
    return y;
}

}  // namespace

class PerturbationEditTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void treeEditsAShapeThenARunRecordsItAndUndoRestoresTheFile() {
        TestWindow w = openWindow(modelPath(kPushModel));
        ModelSession* session = w->session();
        const std::string original = session->document()->toString();
        ModelTreeDock* dock = w->modelTree();
        ModelTreeModel* tree = dock->treeModel();

        // Each perturbation a row: its name, its type and frame, what it acts on and its shape.
        const QModelIndex push = tree->indexForPath(kPush);
        QVERIFY(push.isValid());
        QCOMPARE(push.data().toString(), QStringLiteral("Perturbation [push]"));
        QCOMPARE(push.siblingAtColumn(ModelTreeModel::ValueColumn).data().toString(),
                 QStringLiteral("Force on link3: SquarePulse"));
        QCOMPARE(push.siblingAtColumn(ModelTreeModel::AttributesColumn).data().toString(),
                 QStringLiteral("Type=\"Force\" Parent=\"ground\""));
        QCOMPARE(tree->indexForPath(kPlatform)
                     .siblingAtColumn(ModelTreeModel::ValueColumn)
                     .data()
                     .toString(),
                 QStringLiteral("Motion of base1tx: RampAndHold"));
        const QModelIndex shape = shapeRow(tree, push, 0);
        QCOMPARE(shape.data().toString(), QStringLiteral("ShapeParameters [SquarePulse]"));
        QCOMPARE(shape.siblingAtColumn(ModelTreeModel::ValueColumn).data().toString(),
                 QStringLiteral("0.5 0.1 0.1"));
        QVERIFY(shape.siblingAtColumn(ModelTreeModel::ValueColumn)
                    .data(Qt::ToolTipRole)
                    .toString()
                    .contains("start (s), duration (s), amplitude"));
        // The shapes, and every spline of <Functions>; a Motion cannot jump.
        QCOMPARE(shape.data(ModelTreeModel::ChoicesRole).toStringList(),
                 (QStringList{"SquarePulse", "GaussianPulse", "SineWave", "RampAndHold",
                              "activeforcelengthcurve", "passiveforcelengthcurve",
                              "velocityforcecurve"}));
        const QStringList motion = shapeRow(tree, tree->indexForPath(kPlatform), 0)
                                       .data(ModelTreeModel::ChoicesRole)
                                       .toStringList();
        QVERIFY(!motion.contains("SquarePulse") && motion.contains("RampAndHold"));

        // F2 on the shape: a drop-down of them; GaussianPulse, one undo step.
        makeCurrent(dock, shape);
        QTest::keyClick(dock->view(), Qt::Key_F2);
        auto* combo = dock->view()->findChild<QComboBox*>();
        QVERIFY(combo);
        QCOMPARE(combo->currentText(), QStringLiteral("SquarePulse"));
        const int gaussian = combo->findText("GaussianPulse");
        combo->setCurrentIndex(gaussian);
        emit combo->activated(gaussian);
        QTRY_COMPARE(perturbation(session, "push")->shapes[0].type,
                     model::ShapeType::GaussianPulse);
        QCOMPARE(plain(w->action("Undo")->text()),
                 QStringLiteral("Undo Set shape 1 of push to GaussianPulse"));
        QCOMPARE(shapeRow(tree, tree->indexForPath(kPush), 0).data().toString(),
                 QStringLiteral("ShapeParameters [GaussianPulse]"));

        // F2 on its rows: the table, headed by what a Gaussian's numbers mean; a row added;
        // a cell that is not a number keeps the dialog open and says where.
        QString problem;
        QTimer::singleShot(0, this, [&problem] {
            auto* d = qobject_cast<ShapeRowsDialog*>(QApplication::activeModalWidget());
            if (!d) return;
            QTableWidget* t = d->table();
            QCOMPARE(t->horizontalHeaderItem(0)->text(), QStringLiteral("centre (s)"));
            QCOMPARE(t->horizontalHeaderItem(1)->text(), QStringLiteral("standard deviation (s)"));
            QCOMPARE(t->horizontalHeaderItem(2)->text(), QStringLiteral("amplitude"));
            QCOMPARE(t->rowCount(), 1);
            QCOMPARE(t->item(0, 2)->text(), QStringLiteral("0.1"));
            t->item(0, 0)->setText("1");
            t->item(0, 1)->setText("0.05");
            t->item(0, 2)->setText("0.2");
            t->setCurrentCell(0, 0);
            d->addRowButton()->click();  // a copy of the selected row
            QCOMPARE(t->rowCount(), 2);
            QCOMPARE(t->item(1, 1)->text(), QStringLiteral("0.05"));
            t->item(1, 0)->setText("2");
            t->item(1, 2)->setText("minus");
            d->accept();
            QVERIFY(d->isVisible());
            problem = d->problem();
            t->item(1, 2)->setText("-0.2");
            d->addRowButton()->click();
            d->removeRowButton()->click();  // the new, selected, one
            QCOMPARE(t->rowCount(), 2);
            d->accept();
        });
        makeCurrent(dock, shapeRow(tree, tree->indexForPath(kPush), 0)
                              .siblingAtColumn(ModelTreeModel::ValueColumn));
        QTest::keyClick(dock->view(), Qt::Key_F2);
        QCOMPARE(problem, QStringLiteral("Row 2, amplitude: 'minus' is not a number."));
        QCOMPARE(perturbation(session, "push")->shapes[0].rows,
                 (std::vector<std::array<double, 3>>{{1, 0.05, 0.2}, {2, 0.05, -0.2}}));
        QCOMPARE(plain(w->action("Undo")->text()),
                 QStringLiteral("Undo Set rows of shape 1 of push"));
        const int steps = session->undoStack()->count();

        // What would not compile is refused with the compiler's words, the model kept.
        QSignalSpy refused(session, &ModelSession::editRefused);
        QVERIFY(!w->builder()->setShapeRows("push", 0, {{1, 0, 0.2}}));
        QCOMPARE(refused.size(), 1);
        QVERIFY2(refused.last().at(1).toString().contains(
                     "the standard deviation must be >= 1e-6 s, got 0"),
                 qPrintable(refused.last().at(1).toString()));
        QVERIFY(!tree->setData(shapeRow(tree, tree->indexForPath(kPlatform), 0), "SquarePulse"));
        QCOMPARE(refused.size(), 2);
        QVERIFY2(refused.last().at(1).toString().contains("infinite acceleration"),
                 qPrintable(refused.last().at(1).toString()));
        QVERIFY(!tree->setData(shapeRow(tree, tree->indexForPath(kPush), 0), "nosuchcurve"));
        QCOMPARE(refused.size(), 3);
        QVERIFY(refused.last().at(1).toString().contains("unknown shape 'nosuchcurve'"));
        QCOMPARE(session->undoStack()->count(), steps);
        QCOMPARE(perturbation(session, "push")->shapes[0].rows.size(), std::size_t(2));

        // A run records the edited shape: push_value is the two Gaussians at every sample.
        runFor(w, 2.2);
        const dynamics::Recording rec = w->simulation()->recording();
        const int column = rec.column("push_value");
        QVERIFY(column > 0);
        QVERIFY(rec.rows.size() > 200);
        const model::Perturbation* p = perturbation(session, "push");
        double peak = 0, trough = 0;
        for (const auto& row : rec.rows) {
            QVERIFY(std::abs(row[column] - model::evaluate(*p, row[0]).value) <= 1e-12);
            peak = std::max(peak, row[column]);
            trough = std::min(trough, row[column]);
        }
        QVERIFY2(std::abs(peak - 0.2) < 1e-9 && std::abs(trough + 0.2) < 1e-9,
                 qPrintable(QString("%1 %2").arg(peak).arg(trough)));
        // The file's square pulse (0.1 N on [0.5, 0.6)) is gone: nothing at 0.55 s.
        const auto at055 = std::find_if(rec.rows.begin(), rec.rows.end(),
                                        [](const auto& r) { return r[0] >= 0.55 - 1e-9; });
        QVERIFY(at055 != rec.rows.end() && std::abs((*at055)[column]) < 1e-6);

        // The Plots dock: a curve per perturbation, from those columns.
        PlotDock* plots = w->plots();
        plots->quantityBox()->setCurrentIndex(5);
        QCOMPARE(plots->quantity(), PlotDock::Quantity::Perturbations);
        QCOMPARE(plots->quantityBox()->currentText(), QStringLiteral("Perturbations"));
        QCOMPARE(plots->curves().size(), 2);
        QCOMPARE(plots->curves()[0]->name(), QStringLiteral("push"));
        QCOMPARE(plots->curves()[1]->name(), QStringLiteral("platform"));
        QCOMPARE(plots->curves()[0]->count(), static_cast<int>(rec.rows.size()));
        QVERIFY(std::abs(maxY(plots->curves()[0]) - 0.2) < 1e-9);
        QCOMPARE(plots->verticalAxis()->titleText(), QStringLiteral("perturbation (N, m)"));

        // Undo both edits and the run's duration: the file's text, as loaded.
        QCOMPARE(session->undoStack()->count(), 3);
        for (int i = 0; i < 3; ++i) w->action("Undo")->trigger();
        QCOMPARE(perturbation(session, "push")->shapes[0].type, model::ShapeType::SquarePulse);
        QVERIFY(!session->isModified());
        QCOMPARE(session->document()->toString(), original);
    }

    void addMenuAddsAPerturbationContextMenuAddsShapesDeleteRemoves() {
        TestWindow w = openWindow(modelPath("three_link_pendulum_feedback.nmcb"));
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        ModelSession* session = w->session();
        const std::string original = session->document()->toString();
        QVERIFY(session->model()->perturbations.empty());
        w->modelTree()->selectObject("link2");
        QTimer::singleShot(0, this, [] {
            auto* d = qobject_cast<ElementDialog*>(QApplication::activeModalWidget());
            if (!d) return;
            QCOMPARE(d->text("name"), QStringLiteral("push"));
            QCOMPARE(d->text("body"), QStringLiteral("link2"));  // the selected body
            qobject_cast<QComboBox*>(d->field("type"))->setCurrentText("Moment");
            qobject_cast<QComboBox*>(d->field("shape"))->setCurrentText("SineWave");
            qobject_cast<QLineEdit*>(d->field("direction"))->setText("0 0 1");
            qobject_cast<QLineEdit*>(d->field("row"))->setText("2 0 0.05");
            d->accept();
        });
        QAction* add = w->action("AddPerturbation");
        QVERIFY(add && add->isEnabled());
        add->trigger();
        const model::Model* m = session->model();
        QCOMPARE(m->perturbations.size(), std::size_t(1));
        const model::Perturbation* p = perturbation(session, "push");
        QCOMPARE(p->type, model::PerturbationType::Moment);
        QCOMPARE(p->body, m->findBody("link2"));
        QCOMPARE(p->direction, Eigen::Vector3d(0, 0, 1));
        QCOMPARE(p->shapes[0].type, model::ShapeType::SineWave);
        QCOMPARE(p->shapes[0].rows, (std::vector<std::array<double, 3>>{{2, 0, 0.05}}));
        QCOMPARE(plain(w->action("Undo")->text()), QStringLiteral("Undo Add Perturbation push"));
        QCOMPARE(QString::fromUtf8(w->modelTree()->currentElement()->Name()),
                 QStringLiteral("Perturbation"));

        // EqWrench and the direction are edited as the tree edits other 3-vectors.
        ModelTreeModel* tree = w->modelTree()->treeModel();
        const QModelIndex wrench = tree->indexForPath(kPush + "/EqWrench");
        QVERIFY(wrench.isValid());
        QVERIFY(tree->setData(wrench.siblingAtColumn(ModelTreeModel::ValueColumn), "0 0 0.01"));
        QCOMPARE(perturbation(session, "push")->eqWrench, Eigen::Vector3d(0, 0, 0.01));
        QSignalSpy refused(session, &ModelSession::editRefused);
        QVERIFY(!tree->setData(tree->indexForPath(kPush + "/ApplicationDirection")
                                   .siblingAtColumn(ModelTreeModel::ValueColumn),
                               "0 0 0"));
        QCOMPARE(refused.size(), 1);
        QVERIFY(refused.last().at(1).toString().contains("the direction must not be zero"));

        // Its context menu: another shape, and Delete.
        QMenu* menu = w->builder()->contextMenu(tree->indexForPath(kPush), w.window.get());
        QStringList texts;
        for (QAction* a : menu->actions()) texts << a->text();
        delete menu;
        QVERIFY2(texts.contains("Add Shape to push") &&
                     texts.contains("Delete Perturbation push") &&
                     texts.contains("Add Perturbation…"),
                 qPrintable(texts.join('|')));
        QVERIFY(w->builder()->addShape("push"));
        QCOMPARE(perturbation(session, "push")->shapes.size(), std::size_t(2));
        QCOMPARE(plain(w->action("Undo")->text()), QStringLiteral("Undo Add shape to push"));
        // The second shape deleted with the Delete key; the last one stays (said).
        w->activateWindow();  // (the dialog had it)
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        makeCurrent(w->modelTree(), shapeRow(tree, tree->indexForPath(kPush), 1));
        QTRY_VERIFY(w->modelTree()->view()->hasFocus());
        QTest::keyClick(w->modelTree()->view(), Qt::Key_Delete);
        QCOMPARE(perturbation(session, "push")->shapes.size(), std::size_t(1));
        QCOMPARE(plain(w->action("Undo")->text()), QStringLiteral("Undo Delete shape 2 of push"));
        makeCurrent(w->modelTree(), shapeRow(tree, tree->indexForPath(kPush), 0));
        QTRY_VERIFY(w->modelTree()->view()->hasFocus());
        QTest::keyClick(w->modelTree()->view(), Qt::Key_Delete);
        QCOMPARE(refused.size(), 2);
        QVERIFY(refused.last().at(1).toString().contains("delete the perturbation instead"));
        QCOMPARE(perturbation(session, "push")->shapes.size(), std::size_t(1));
        // The perturbation itself.
        makeCurrent(w->modelTree(), tree->indexForPath(kPush));
        QTRY_VERIFY(w->modelTree()->view()->hasFocus());
        QTest::keyClick(w->modelTree()->view(), Qt::Key_Delete);
        QVERIFY(session->model()->perturbations.empty());
        QCOMPARE(plain(w->action("Undo")->text()), QStringLiteral("Undo Delete Perturbation push"));

        // Five steps back: the file as it was.
        for (int i = 0; i < 5; ++i) w->action("Undo")->trigger();
        QVERIFY(!session->isModified());
        QCOMPARE(session->document()->toString(), original);
    }

    void plotsOverlayThePerturbationsOfPastRuns() {
        TestWindow w = openWindow(modelPath(kPushModel));
        PlotDock* plots = w->plots();
        plots->setQuantity(PlotDock::Quantity::Perturbations);
        runFor(w, 0.7);
        QVERIFY(std::abs(maxY(plots->curves()[0]) - 0.1) < 1e-12);
        // A stronger push, run again: the last run drawn dashed behind.
        w->action("Reset")->trigger();
        QVERIFY(w->builder()->setShapeRows("push", 0, {{0.5, 0.1, 0.3}}));
        runFor(w, 0.7);
        QCOMPARE(plots->curves()[0]->name(), QStringLiteral("push"));
        QVERIFY(std::abs(maxY(plots->curves()[0]) - 0.3) < 1e-12);
        const QLineSeries* past = nullptr;
        for (const QLineSeries* s : plots->overlays())
            if (s->name() == QStringLiteral("push (run −1)")) past = s;
        QVERIFY(past);
        QCOMPARE(past->pen().style(), Qt::DashLine);
        QVERIFY(std::abs(maxY(past) - 0.1) < 1e-12);
        QCOMPARE(plots->overlays().size(), 2);  // push and platform
        // A renamed perturbation is not the past run's: no overlay for it.
        QVERIFY(w->modelTree()->treeModel()->setData(
            w->modelTree()->treeModel()->indexForPath(kPush), "nudge"));
        QCOMPARE(plots->curves()[0]->name(), QStringLiteral("nudge"));
        QCOMPARE(plots->overlays().size(), 1);  // platform only
    }
};

QTEST_MAIN(PerturbationEditTest)
#include "PerturbationEditTest.moc"
