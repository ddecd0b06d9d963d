// Building the model in the window (issue 13): the tutorial's ten muscles added to the
// three-link pendulum give the tutorial's equilibrium; a muscle placed by clicking on bodies;
// a path point added by a click and dragged; bodies and DOFs from the dialogs; deleting what
// others refer to is refused with the list; every edit is one undo step.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QLineEdit>
#include <QMenu>
#include <QTest>
#include <QTimer>
#include <QTreeView>
#include <cmath>

#include "ElementDialog.h"
#include "../support/SeedModelParts.h"
#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "ModelBuilder.h"
#include "session/ModelSession.h"
#include "ModelTreeDock.h"
#include "ModelTreeModel.h"
#include "ViewportWidget.h"
#include "FrameRenderer.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using namespace sinew::gui;
using namespace sinew::testing;

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;

// A pixel (widget coordinates) showing `object` with the same object all around it.
QPoint pixelOf(ViewportWidget* v, const char* object) {
    const QSize s = v->frameSize();
    const std::vector<int> ids =
        v->renderer()->objectIds(v->scene(), v->camera(), s.width(), s.height());
    const int id = v->scene().findObject(object);
    const qreal dpr = v->devicePixelRatioF();
    long sx = 0, sy = 0, n = 0;
    for (int k = 3; k >= 1 && n == 0; k -= 2)  // well inside; for a small object, just inside
        for (int i = 0; i < static_cast<int>(ids.size()); ++i) {
            const int x = i % s.width(), y = i / s.width();
            if (ids[i] != id || x < k || y < k || x >= s.width() - k || y >= s.height() - k)
                continue;
            if (ids[i - k] == id && ids[i + k] == id && ids[i - k * s.width()] == id &&
                ids[i + k * s.width()] == id)
                sx += x, sy += y, ++n;
        }
    if (n == 0) return {-1, -1};
    // The middle of the object's inner pixels (a link's is on it: it is convex).
    return QPoint(static_cast<int>(sx / n / dpr), static_cast<int>(sy / n / dpr));
}

const model::Muscle* muscleNamed(const model::Model* m, const char* name) {
    const int i = m ? m->findMuscle(name) : -1;
    return i >= 0 ? &m->muscles[i] : nullptr;
}

}  // namespace

class BuildTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void tutorialMusclesGiveTheTutorialsEquilibrium() {
        TestWindow w = openWindow(modelPath("three_link_pendulum.nmcb"));
        ModelBuilder* b = w->builder();
        const int before = w->session()->undoStack()->count();
        for (const model::MuscleSpec& m : sinew::testing::tutorialMuscles())
            QVERIFY(b->addMuscle(m));
        QCOMPARE(w->session()->undoStack()->count(), before + 10);  // one step each
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'),
                 QStringLiteral("Undo Add Muscle MuscleLink23B"));
        QCOMPARE(w->session()->model()->muscles.size(), std::size_t(10));
        QCOMPARE(w->session()->model()->neurons.size(), std::size_t(10));
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(s));
        QVERIFY(w->equilibrate());
        // The same activations as the shipped model's equilibrium at 20 degrees.
        model::LoadedModel shipped = model::loadModel(modelPath().toStdString());
        QVERIFY(shipped.compiled.ok());
        for (const char* dof : {"link1rz", "link2rz", "link3rz"})
            QVERIFY(model::setDofState(*shipped.document, dof, 20 * kDegree, 0));
        dynamics::Simulation sim(*model::compile(*shipped.document).model);
        QVERIFY(analysis::equilibrate(sim).solved());
        const model::Model* m = w->session()->model();
        for (std::size_t n = 0; n < sim.model().neurons.size(); ++n) {
            const int mine = m->findNeuron(sim.model().neurons[n].name);
            QVERIFY(mine >= 0);
            QVERIFY2(
                std::abs(m->neurons[mine].synapse - sim.neuronSynapse(static_cast<int>(n))) < 1e-9,
                qPrintable(QString::fromStdString(sim.model().neurons[n].name)));
        }
        // Undo takes them back one by one.
        for (int i = 0; i < 3 + 1 + 10; ++i) w->action("Undo")->trigger();
        QVERIFY(w->session()->model()->muscles.empty());
        QVERIFY(w->session()->model()->neurons.empty());
    }

    void muscleByClickingOnBodies() {
        TestWindow w = openWindow(modelPath("three_link_pendulum.nmcb"));
        ViewportWidget* v = w->viewport();
        w->action("View_front")->trigger();
        QVERIFY(waitSettled(v));
        ModelBuilder* b = w->builder();
        model::MuscleSpec spec;
        spec.name = "MuscleClick";
        b->startMuscle(spec);
        QVERIFY(v->isPlacing());
        QVERIFY(v->placementPrompt().contains("where MuscleClick starts"));
        QVERIFY(waitSettled(v));
        // (The base hides under link1's joint: a point on it is typed, see the dialog test.)
        const QPoint onBase = pixelOf(v, "link1"), onLink2 = pixelOf(v, "link2");
        QVERIFY(onBase.x() >= 0 && onLink2.x() >= 0);
        QTest::mouseClick(v, Qt::LeftButton, {}, onBase);
        QTest::mouseClick(v, Qt::LeftButton, {}, onLink2);
        QCOMPARE(b->pendingMuscle().path.size(), std::size_t(2));
        QCOMPARE(QString::fromStdString(b->pendingMuscle().path[0].body), QStringLiteral("link1"));
        QCOMPARE(QString::fromStdString(b->pendingMuscle().path[1].body), QStringLiteral("link2"));
        QVERIFY(v->placementPrompt().contains("Enter adds MuscleClick"));
        // Backspace takes the last one back; a click puts it again.
        QTest::keyClick(v, Qt::Key_Backspace);
        QCOMPARE(b->pendingMuscle().path.size(), std::size_t(1));
        QTest::mouseClick(v, Qt::LeftButton, {}, onLink2);
        const int edits = w->session()->undoStack()->index();
        QTest::keyClick(v, Qt::Key_Return);
        QVERIFY(!v->isPlacing());
        QCOMPARE(w->session()->undoStack()->index(), edits + 1);
        const model::Model* m = w->session()->model();
        const model::Muscle* mu = muscleNamed(m, "MuscleClick");
        QVERIFY(mu);
        QCOMPARE(m->neurons[mu->neuron].name, std::string("NeuronClick"));
        QCOMPARE(mu->path[1].body, m->findBody("link2"));
        // The point is on link2's surface: about a link radius from its axis (x = z = 0, up
        // to 0.24 m along y), as seen from the front (z towards the camera).
        const Eigen::Vector3d p = mu->path[1].location;
        const double r = v->scene().linkRadius;
        QVERIFY2(p.y() > -r && p.y() < 0.24 + r, qPrintable(QString::number(p.y())));
        QVERIFY2(
            std::abs(std::hypot(p.x(), p.z()) - r) < 0.25 * r + 2e-4,
            qPrintable(
                QStringLiteral("%1 %2 %3, radius %4").arg(p.x()).arg(p.y()).arg(p.z()).arg(r)));
        QVERIFY(p.z() > 0);
        // The muscle is selected, in the tree and the view.
        QCOMPARE(v->highlight(), QStringLiteral("MuscleClick"));
        w->action("Undo")->trigger();
        QVERIFY(!muscleNamed(w->session()->model(), "MuscleClick"));
        QCOMPARE(w->session()->model()->neurons.size(), std::size_t(0));
        // Esc gives up, adding nothing.
        b->startMuscle(spec);
        QTest::mouseClick(v, Qt::LeftButton, {}, onBase);
        QTest::keyClick(v, Qt::Key_Escape);
        QVERIFY(!v->isPlacing() && !b->isPlacing());
        QCOMPARE(w->session()->undoStack()->index(), edits);
    }

    void pathPointByClickThenDragged() {
        TestWindow w = openWindow();
        ViewportWidget* v = w->viewport();
        w->action("View_front")->trigger();
        w->modelTree()->selectObject(QStringLiteral("MuscleLink12A"));
        QVERIFY(waitSettled(v));
        QCOMPARE(v->handles().size(), std::size_t(2));  // the selected muscle's points
        QVERIFY(w->action("AddPathPoint")->isEnabled());
        w->action("AddPathPoint")->trigger();
        QVERIFY(v->isPlacing());
        QVERIFY(waitSettled(v));
        const QPoint onLink1 = pixelOf(v, "link1");
        QTest::mouseClick(v, Qt::LeftButton, {}, onLink1);
        QVERIFY(!v->isPlacing());
        const model::Model* m = w->session()->model();
        const model::Muscle* mu = muscleNamed(m, "MuscleLink12A");
        QCOMPARE(mu->path.size(), std::size_t(3));
        QCOMPARE(mu->path[1].body, m->findBody("link1"));  // between base and link2
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'),
                 QStringLiteral("Undo Add path point to MuscleLink12A"));

        // Drag the new point 30 pixels to the right: it stays on link1, moves along +X.
        QVERIFY(waitSettled(v));
        QCOMPARE(v->handles().size(), std::size_t(3));
        const QPoint at = v->widgetPosition(v->handles()[1]).toPoint();
        const double x0 = mu->path[1].location.x();
        const int edits = w->session()->undoStack()->count();
        QTest::mousePress(v, Qt::LeftButton, {}, at);
        for (int dx = 5; dx <= 30; dx += 5) QTest::mouseMove(v, at + QPoint(dx, 0));
        QTest::mouseRelease(v, Qt::LeftButton, {}, at + QPoint(30, 0));
        m = w->session()->model();
        mu = muscleNamed(m, "MuscleLink12A");
        QCOMPARE(mu->path[1].body, m->findBody("link1"));
        QVERIFY2(mu->path[1].location.x() > x0 + 0.005,
                 qPrintable(QString::number(mu->path[1].location.x())));
        QCOMPARE(w->session()->undoStack()->count(), edits + 1);  // one drag, one step
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'),
                 QStringLiteral("Undo Move path point 2 of MuscleLink12A"));
        QCOMPARE(v->highlight(), QStringLiteral("MuscleLink12A"));
        w->action("Undo")->trigger();
        QCOMPARE(muscleNamed(w->session()->model(), "MuscleLink12A")->path[1].location.x(), x0);
    }

    void deletingSaysWhatRefersToIt() {
        TestWindow w = openWindow();
        ModelTreeDock* tree = w->modelTree();
        tree->selectObject(QStringLiteral("link2"));
        QAction* del = w->builder()->deleteAction();
        QVERIFY(del->isEnabled());
        QCOMPARE(del->text().remove('&'), QStringLiteral("Delete RigidBody link2"));
        const int edits = w->session()->undoStack()->count();
        del->trigger();
        QCOMPARE(w.prompts->errors.size(), 1);
        QVERIFY2(w.prompts->errors[0].contains(
                     "RigidBody link2 cannot be deleted: 7 elements refer to it"),
                 qPrintable(w.prompts->errors[0]));
        QVERIFY(w.prompts->errors[0].contains("RigidBody link3 (its FrameLocation Parent)"));
        QCOMPARE(w->session()->undoStack()->count(), edits);
        // The tree's context menu: what can be added there, and Delete.
        const QModelIndex link2 = tree->treeModel()->indexForObject(QStringLiteral("link2"));
        QMenu* menu = w->builder()->contextMenu(link2, w.window.get());
        QStringList texts;
        for (QAction* a : menu->actions()) texts << a->text();
        QVERIFY2(texts.contains("Add Body Attached to link2…") &&
                     texts.contains("Add Degree of Freedom to link2…") &&
                     texts.contains("Delete RigidBody link2"),
                 qPrintable(texts.join(" | ")));
        delete menu;
        // A muscle goes with its motor neuron, in one step, from its menu.
        const QModelIndex muscle =
            tree->treeModel()->indexForObject(QStringLiteral("MuscleLink1A"));
        menu = w->builder()->contextMenu(muscle, w.window.get());
        QAction* remove = nullptr;
        for (QAction* a : menu->actions())
            if (a->text() == QStringLiteral("Delete Muscle MuscleLink1A (and its motor neuron)"))
                remove = a;
        QVERIFY(remove);
        remove->trigger();
        delete menu;
        QVERIFY(!muscleNamed(w->session()->model(), "MuscleLink1A"));
        QCOMPARE(w->session()->model()->findNeuron("NeuronLink1A"), -1);
        w->action("Undo")->trigger();
        QVERIFY(muscleNamed(w->session()->model(), "MuscleLink1A"));
        QVERIFY(w->session()->model()->findNeuron("NeuronLink1A") >= 0);
        // The Delete key in the tree deletes a path point; a muscle cannot keep one point.
        tree->selectPath(QStringLiteral(
            "NeuromechanicFile/Muscles/Muscle[MuscleLink1A]/Model/MusclePath/Point"));
        QVERIFY(tree->currentElement());
        tree->view()->setFocus();
        QTRY_VERIFY(tree->view()->hasFocus());
        QTest::keyClick(tree->view(), Qt::Key_Delete);
        QCOMPARE(w.prompts->errors.size(), 2);
        QVERIFY2(w.prompts->errors[1].contains("a muscle path needs at least 2 points"),
                 qPrintable(w.prompts->errors[1]));
        QCOMPARE(muscleNamed(w->session()->model(), "MuscleLink1A")->path.size(), std::size_t(2));
    }

    void bodiesAndDofsFromTheDialogs() {
        TestWindow w = openWindow(modelPath("three_link_pendulum.nmcb"));
        w->modelTree()->selectObject(QStringLiteral("link3"));
        // Add Body: the dialog proposes link4 on link3 at its tip, with a rotation about Z.
        auto answer = [&](std::function<void(ElementDialog*)> fill) {
            QTimer::singleShot(0, this, [fill] {
                auto* d = qobject_cast<ElementDialog*>(QApplication::activeModalWidget());
                if (!d) return;
                fill(d);
            });
        };
        answer([](ElementDialog* d) {
            QCOMPARE(d->text("name"), QStringLiteral("link4"));
            QCOMPARE(d->text("parent"), QStringLiteral("link3"));
            QCOMPARE(d->numbers("location"), (std::vector<double>{0, 0.24, 0}));
            qobject_cast<QLineEdit*>(d->field("mass"))->setText("heavy");
            d->accept();  // refused: stays open and says why
            QVERIFY(d->isVisible());
            QVERIFY(d->problem().contains("Mass (kg) takes one number"));
            qobject_cast<QLineEdit*>(d->field("mass"))->setText("0.2");
            d->accept();
        });
        w->action("AddBody")->trigger();
        const model::Model* m = w->session()->model();
        const int link4 = m->findBody("link4");
        QVERIFY(link4 >= 0);
        QCOMPARE(m->bodies[link4].mass, 0.2);
        QCOMPARE(m->bodies[link4].parent, m->findBody("link3"));
        QCOMPARE(m->bodies[link4].dofs.size(), std::size_t(1));
        QCOMPARE(m->bodies[link4].dofs[0].name, std::string("link4rz"));
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'),
                 QStringLiteral("Undo Add Body link4"));
        // A body that would not compile (no mass) is refused with the compiler's words.
        answer([](ElementDialog* d) {
            qobject_cast<QLineEdit*>(d->field("mass"))->setText("0");
            d->accept();
        });
        w->action("AddBody")->trigger();
        QCOMPARE(w.prompts->errors.size(), 1);
        QVERIFY2(w.prompts->errors[0].contains("Mass must be > 0"),
                 qPrintable(w.prompts->errors[0]));
        // Add Degree of Freedom: a locked translation of link4.
        w->modelTree()->selectObject(QStringLiteral("link4"));
        answer([](ElementDialog* d) {
            QCOMPARE(d->text("body"), QStringLiteral("link4"));
            qobject_cast<QLineEdit*>(d->field("name"))->setText("link4ty");
            qobject_cast<QComboBox*>(d->field("type"))->setCurrentText("Translation");
            qobject_cast<QLineEdit*>(d->field("axis"))->setText("0 1 0");
            d->accept();
        });
        w->action("AddDof")->trigger();
        m = w->session()->model();
        QCOMPARE(m->bodies[m->findBody("link4")].dofs.size(), std::size_t(2));
        QCOMPARE(m->bodies[m->findBody("link4")].dofs[1].type, model::DofType::Translation);
        // Add Muscle with its path typed (the tutorial's exact points): added at once.
        answer([](ElementDialog* d) {
            qobject_cast<QLineEdit*>(d->field("name"))->setText("MuscleLink1A");
            qobject_cast<QLineEdit*>(d->field("neuron"))->setText("NeuronLink1A");
            qobject_cast<QLineEdit*>(d->field("path"))->setText("base -0.03 0 0; link1 0 0.12");
            d->accept();  // a point lacks a number
            QVERIFY(d->problem().contains("body x y z"));
            qobject_cast<QLineEdit*>(d->field("path"))->setText("base -0.03 0 0; link1 0 0.12 0");
            d->accept();
        });
        w->action("AddMuscle")->trigger();
        QVERIFY(!w->viewport()->isPlacing());
        m = w->session()->model();
        const model::Muscle* typed = muscleNamed(m, "MuscleLink1A");
        QVERIFY(typed);
        QCOMPARE(typed->path[0].body, m->findBody("base"));
        QCOMPARE(typed->path[0].location, Eigen::Vector3d(-0.03, 0, 0));
        QCOMPARE(typed->path[1].location, Eigen::Vector3d(0, 0.12, 0));
        QCOMPARE(m->neurons[typed->neuron].name, std::string("NeuronLink1A"));
        // Add Neuron.
        answer([](ElementDialog* d) { d->accept(); });
        w->action("AddNeuron")->trigger();
        QCOMPARE(w->session()->model()->neurons.size(), std::size_t(2));
        QCOMPARE(w->session()->model()->neurons[1].name, std::string("Neuron"));
        QCOMPARE(w->session()->model()->neurons[1].synapse, 0.11);
    }
};

QTEST_MAIN(BuildTest)
#include "BuildTest.moc"
