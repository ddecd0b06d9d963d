// The window's shortcuts work wherever the focus is (issue 13): in a spin box after Enter, in
// the model tree's search box, in the tree; a field keeps only the keys it needs for an edit
// of its own (Undo of text typed and not yet committed).
#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QTest>
#include <QTimer>
#include <QTreeView>

#include "GuiTestSupport.h"
#include "JointEditor.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "ModelTreeDock.h"
#include "session/SimulationController.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;

double position(MainWindow* w, const char* dof) {
    const auto* m = w->session()->model();
    return m->dof(*m->findDof(dof)).position;
}

}  // namespace

class ShortcutTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void undoAndRedoAfterEnterInASpinBox() {
        TestWindow w = openWindow();
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        JointEditor* j = w->jointEditor();
        QDoubleSpinBox* spin = j->spinBox(j->findDof("link1rz"));
        spin->setFocus();
        QTRY_VERIFY(spin->hasFocus());
        spin->selectAll();
        QTest::keyClicks(spin, "20");
        QTest::keyClick(spin, Qt::Key_Return);  // what the tutorial says to do
        QCOMPARE(position(w.window.get(), "link1rz"), 20 * kDegree);
        QVERIFY(spin->hasFocus());

        QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(position(w.window.get(), "link1rz"), 0.0);
        QCOMPARE(spin->value(), 0.0);
        QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(position(w.window.get(), "link1rz"), 20 * kDegree);
        QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier);
        QTest::keyClick(spin, Qt::Key_Y, Qt::ControlModifier);  // the other Redo
        QCOMPARE(position(w.window.get(), "link1rz"), 20 * kDegree);
    }

    void typedTextKeepsItsOwnUndo() {
        TestWindow w = openWindow();
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        QVERIFY(w->applyDofSetting("link2rz=10deg"));
        const int edits = w->session()->undoStack()->index();
        JointEditor* j = w->jointEditor();
        QDoubleSpinBox* spin = j->spinBox(j->findDof("link3rz"));
        spin->setFocus();
        QTRY_VERIFY(spin->hasFocus());
        spin->selectAll();
        QTest::keyClicks(spin, "7");  // typed, not committed
        QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier);
        // The field undid its typing; the model's last edit stays.
        QCOMPARE(w->session()->undoStack()->index(), edits);
        QCOMPARE(position(w.window.get(), "link2rz"), 10 * kDegree);
        QCOMPARE(spin->value(), 0.0);

        // The same in the search box: typing is undone there first, then the model's edit.
        QLineEdit* search = w->modelTree()->searchBox();
        search->setFocus();
        QTRY_VERIFY(search->hasFocus());
        QTest::keyClicks(search, "Mass");
        QTest::keyClick(search, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(search->text(), QString());
        QCOMPARE(w->session()->undoStack()->index(), edits);
        QTest::keyClick(search, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w->session()->undoStack()->index(), edits - 1);
        QCOMPARE(position(w.window.get(), "link2rz"), 0.0);
    }

    void windowShortcutsFromTheSearchBoxAndTheTree() {
        TestWindow w = openWindow();
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        QLineEdit* search = w->modelTree()->searchBox();
        search->setFocus();
        QTRY_VERIFY(search->hasFocus());
        QTest::keyClicks(search, "link");
        // Ctrl+E (end of line in a line edit on X11) exports a screenshot.
        bool dialogShown = false;
        QTimer::singleShot(0, this, [&] {
            if (auto* d = qobject_cast<QDialog*>(QApplication::activeModalWidget())) {
                dialogShown = d->windowTitle().contains(QStringLiteral("Screenshot"));
                d->reject();
            }
        });
        QTest::keyClick(search, Qt::Key_E, Qt::ControlModifier);
        QVERIFY(dialogShown);
        QCOMPARE(search->text(), QStringLiteral("link"));
        w->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));

        // F6 equilibrates, F5 runs, Ctrl+R resets, with the focus in the tree.
        QTreeView* tree = w->modelTree()->view();
        tree->setFocus();
        QTRY_VERIFY(tree->hasFocus());
        QVERIFY(w->applyDofSetting("link1rz=20deg"));
        w->log()->clear();
        QTest::keyClick(tree, Qt::Key_F6);
        QVERIFY(w->log()->text().contains(QStringLiteral("Minimize:")));
        w->action("RealTime")->setChecked(false);
        QTest::keyClick(search, Qt::Key_F5);
        QTRY_COMPARE_WITH_TIMEOUT(w->simulation()->state(), SimulationController::State::Finished,
                                  60000);
        QTest::keyClick(search, Qt::Key_R, Qt::ControlModifier);
        QCOMPARE(w->simulation()->state(), SimulationController::State::Idle);
    }

    void fieldsKeepTheirEditingKeys() {
        TestWindow w = openWindow();
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        QLineEdit* search = w->modelTree()->searchBox();
        search->setFocus();
        QTRY_VERIFY(search->hasFocus());
        QTest::keyClicks(search, "Mass");
        QTest::keyClick(search, Qt::Key_A, Qt::ControlModifier);
        QTest::keyClick(search, Qt::Key_Delete);
        QCOMPARE(search->text(), QString());
    }
};

QTEST_MAIN(ShortcutTest)
#include "ShortcutTest.moc"
