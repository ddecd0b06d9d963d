// The layout (issue 13): in a small window the 3-D view keeps its share and the timeline
// stays in sight; a larger window gives the docks their sizes back; View -> Reset Layout
// puts every dock back.
#include <QAction>
#include <QLabel>
#include <QSlider>
#include <QTest>
#include <QToolBar>
#include <QToolButton>

#include "EquilibrationEditor.h"
#include "GuiTestSupport.h"
#include "InspectorDock.h"
#include "JointEditor.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "ModelTreeDock.h"
#include "PlotDock.h"
#include "ViewportWidget.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

// True when the widget is shown inside the window (not hidden in a toolbar's overflow).
bool inSight(QWidget* w, QWidget* window) {
    if (!w->isVisible()) return false;
    const QRect r(w->mapTo(window, QPoint(0, 0)), w->size());
    return window->rect().contains(r);
}

bool overflowing(QToolBar* bar) {
    for (auto* b : bar->findChildren<QToolButton*>(QStringLiteral("qt_toolbar_ext_button")))
        if (b->isVisible()) return true;
    return false;
}

}  // namespace

class LayoutTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void smallWindowsGiveTheViewPriority() {
        TestWindow w = openWindow();
        QTest::qWait(50);
        const int tree = w->modelTree()->width(), joints = w->jointEditor()->width(),
                  log = w->log()->height();
        QVERIFY(tree >= 300 && joints >= 400 && log >= 200);
        for (const QSize size : {QSize(1024, 640), QSize(800, 600)}) {
            w->resize(size);
            QTRY_VERIFY(w->width() == size.width());
            ViewportWidget* v = w->viewport();
            QTRY_VERIFY2(
                v->width() >= 0.39 * w->width(),
                qPrintable(QStringLiteral("view %1 px of %2").arg(v->width()).arg(w->width())));
            QVERIFY2(
                v->height() >= 0.35 * w->height(),
                qPrintable(
                    QStringLiteral("view %1 px high of %2").arg(v->height()).arg(w->height())));
            QVERIFY(inSight(w->timeline(), w.window.get()));
            QVERIFY(inSight(w->timeLabel(), w.window.get()));
            auto* bar = w->findChild<QToolBar*>(QStringLiteral("SimulationToolBar"));
            QVERIFY(!overflowing(bar));
            QVERIFY(!overflowing(w->findChild<QToolBar*>(QStringLiteral("TimelineToolBar"))));
        }
        // Enlarged again: the docks get their sizes back.
        w->resize(1400, 900);
        QTRY_VERIFY2(std::abs(w->modelTree()->width() - tree) <= 4,
                     qPrintable(QStringLiteral("%1 vs %2").arg(w->modelTree()->width()).arg(tree)));
        QVERIFY(std::abs(w->jointEditor()->width() - joints) <= 4);
        QVERIFY(std::abs(w->log()->height() - log) <= 4);
    }

    void resetLayoutPutsEveryDockBack() {
        TestWindow w = openWindow();
        QTest::qWait(50);
        const int tree = w->modelTree()->width();
        w->modelTree()->setFloating(true);
        w->log()->hide();
        w->removeDockWidget(w->jointEditor());
        w->addDockWidget(Qt::LeftDockWidgetArea, w->jointEditor());
        w->jointEditor()->show();
        w->plots()->setFloating(true);
        QVERIFY(w->action("ResetLayout"));
        w->action("ResetLayout")->trigger();
        QTest::qWait(50);
        QVERIFY(!w->modelTree()->isFloating());
        QCOMPARE(w->dockWidgetArea(w->modelTree()), Qt::LeftDockWidgetArea);
        QCOMPARE(w->dockWidgetArea(w->inspector()), Qt::LeftDockWidgetArea);
        QCOMPARE(w->dockWidgetArea(w->jointEditor()), Qt::RightDockWidgetArea);
        QCOMPARE(w->dockWidgetArea(w->equilibrationEditor()), Qt::RightDockWidgetArea);
        QCOMPARE(w->dockWidgetArea(w->log()), Qt::BottomDockWidgetArea);
        QVERIFY(!w->plots()->isFloating());
        QVERIFY(w->log()->isVisible());
        QVERIFY(w->tabifiedDockWidgets(w->log()).contains(w->plots()));
        QVERIFY(w->inspector()->isVisible() && w->jointEditor()->isVisible() &&
                w->equilibrationEditor()->isVisible());
        QVERIFY(std::abs(w->modelTree()->width() - tree) <= 4);
        // The inspector below the tree, the equilibration editor below the joints.
        QVERIFY(w->inspector()->y() > w->modelTree()->y());
        QVERIFY(w->equilibrationEditor()->y() > w->jointEditor()->y());
    }
};

QTEST_MAIN(LayoutTest)
#include "LayoutTest.moc"
