// Tools > Most Stable Equilibrium: the activation-pattern study at the posture shown, its
// distribution in the log, and the most stable pattern in the Document as one undo step;
// Cancel (in the settings or during the sampling) changes nothing.
#include <QAction>
#include <QApplication>
#include <QProgressDialog>
#include <QPushButton>
#include <QStatusBar>
#include <QTest>
#include <QTimer>
#include <QUndoStack>

#include "GuiTestSupport.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "sinew/analysis/ActivationPatterns.h"
#include "sinew/io/Document.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

void tutorialPosture(TestWindow& w) {
    for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"}) {
        QString error;
        QVERIFY2(w->applyDofSetting(QString::fromLatin1(s), &error), qPrintable(error));
    }
}

}  // namespace

class MostStableTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void appliesTheStudysPatternAsOneUndoStep() {
        TestWindow w = openWindow();
        tutorialPosture(w);
        const std::string before = w->session()->document()->toString();
        const int steps = w->session()->undoStack()->count();
        // What the library gives for the same posture and settings (the study is the same
        // whatever the number of threads).
        sinew::analysis::PatternStudyOptions options;
        options.samples = 60;
        options.sampler.seed = 7;
        const sinew::analysis::PatternStudy expected =
            sinew::analysis::studyActivationPatterns(*w->session()->model(), options);
        QVERIFY(expected.best.solved());
        sinew::io::Document want;
        sinew::io::LoadError loadError;
        QVERIFY(want.loadString(before, "want.nmcb", &loadError));
        QVERIFY(sinew::analysis::writeEquilibrium(expected.best, want));

        w.prompts->patternStudy = PatternStudySettings{60, 7, true};
        QVERIFY(w->action("MostStable")->isEnabled());
        QVERIFY(w->findMostStableEquilibrium());
        QCOMPARE(w->session()->document()->toString(), want.toString());
        QCOMPARE(w->session()->undoStack()->count(), steps + 1);
        QCOMPARE(w->session()->undoStack()->undoText(), QStringLiteral("Most Stable Equilibrium"));
        const QString log = w->log()->text();
        for (const char* part :
             {"Activation patterns of", "60 of 60 sampled", "stable (no UNM or UOM)",
              "most stable sampled", "the chosen pattern", "MuscleLink23B"})
            QVERIFY2(log.contains(QString::fromLatin1(part)), part);
        QVERIFY(w->statusBar()->currentMessage().startsWith("Most stable of 60 patterns"));
        w->session()->undoStack()->undo();
        QCOMPARE(w->session()->document()->toString(), before);
    }

    void cancelledSettingsChangeNothing() {
        TestWindow w = openWindow();
        const std::string before = w->session()->document()->toString();
        w.prompts->patternStudy.reset();
        QVERIFY(!w->findMostStableEquilibrium());
        QCOMPARE(w->session()->document()->toString(), before);
        QCOMPARE(w->session()->undoStack()->count(), 0);
    }

    void cancelDuringTheSamplingChangesNothing() {
        TestWindow w = openWindow();
        tutorialPosture(w);
        const std::string before = w->session()->document()->toString();
        const int steps = w->session()->undoStack()->count();
        w.prompts->patternStudy = PatternStudySettings{100000, 1, true};
        bool sawDialog = false;
        QTimer cancel;  // presses Cancel once the progress dialog shows some progress
        QObject::connect(&cancel, &QTimer::timeout, [&] {
            for (QWidget* top : QApplication::topLevelWidgets())
                if (auto* d = qobject_cast<QProgressDialog*>(top);
                    d && d->isVisible() && d->value() > 0) {
                    auto* button = d->findChild<QPushButton*>();
                    QVERIFY(button && button->text().contains("Cancel"));
                    sawDialog = true;
                    QTest::mouseClick(button, Qt::LeftButton);
                    cancel.stop();
                }
        });
        cancel.start(100);
        QVERIFY(!w->findMostStableEquilibrium());
        QVERIFY(sawDialog);
        QCOMPARE(w->session()->document()->toString(), before);
        QCOMPARE(w->session()->undoStack()->count(), steps);
        QVERIFY(w->log()->text().contains("Cancelled after"));
        QVERIFY(w->log()->text().contains("of 100000 patterns: the model was not changed"));
    }
};

QTEST_MAIN(MostStableTest)
#include "MostStableTest.moc"
