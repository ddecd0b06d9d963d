// The plots dock: the samples against time, one curve per unlocked DOF or muscle, a cursor
// at the sample shown, and a click that shows the sample nearest its time.
#include <QAction>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineSeries>
#include <QScatterSeries>
#include <QSlider>
#include <QDir>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>
#include <QValueAxis>
#include <cmath>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "ModelSession.h"
#include "PlotDock.h"
#include "SimulationController.h"
#include "sinew/model/DocumentEdits.h"

using namespace sinew::gui;
using namespace sinew::gui::testing;

class PlotTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void curvesFollowTheSamples() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"}) QVERIFY(w->applyDofSetting(s));
        PlotDock* plots = w->plots();
        QVERIFY(plots);
        QCOMPARE(plots->curves().size(), 3);  // the unlocked DOFs; the base is locked
        QCOMPARE(plots->curves()[1]->name(), QStringLiteral("link2rz"));
        QCOMPARE(plots->curves()[0]->count(), 0);

        SimulationController* c = w->simulation();
        w->durationBox()->setValue(0.3);
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        const auto& samples = c->samples();
        QCOMPARE(samples.size(), std::size_t(31));
        QLineSeries* link2 = plots->curves()[1];
        QCOMPARE(link2->count(), 31);
        QVERIFY(std::abs(link2->at(0).y() - 20.0) < 1e-9);  // degrees
        const int dof = w->session()->simulation()->findDof("link2rz");
        QVERIFY(std::abs(link2->at(30).y() - samples[30].positions[dof] * 180 / M_PI) < 1e-9);
        QCOMPARE(link2->at(30).x(), samples[30].time);
        QCOMPARE(plots->cursorTime(), samples.back().time);
        auto* axis = qobject_cast<QValueAxis*>(plots->chart()->axes(Qt::Horizontal).front());
        QCOMPARE(axis->max(), samples.back().time);

        // Forces: one curve per muscle, in newtons.
        plots->quantityBox()->setCurrentIndex(2);
        QCOMPARE(plots->quantity(), PlotDock::Quantity::Forces);
        QCOMPARE(plots->curves().size(), 10);
        QCOMPARE(plots->curves()[4]->at(7).y(), samples[7].forces[4]);

        // The timeline moves the cursor; the nearest sample to a time is what a click shows.
        w->timeline()->setValue(12);
        QCOMPARE(plots->cursorTime(), samples[12].time);
        QCOMPARE(plots->sampleNearest(0.1149), 11);
        QCOMPARE(plots->sampleNearest(0.1151), 12);
        QCOMPARE(plots->sampleNearest(-5), 0);
        QCOMPARE(plots->sampleNearest(99), 30);
        // A real click in the plot area, at about t = 0.2 s.
        auto* view = plots->findChild<QChartView*>(QStringLiteral("PlotView"));
        QVERIFY(view);
        plots->show();
        plots->raise();
        QVERIFY(QTest::qWaitForWindowExposed(w.window.get()));
        const QPointF at = plots->chart()->mapToPosition(QPointF(0.2, axis->min()), plots->curves()[0]);
        QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, QPoint(int(at.x()), int(plots->chart()->plotArea().center().y())));
        QTRY_VERIFY(std::abs(c->time() - 0.2) < 0.011);

        // Saved as a picture, atomically; a folder that does not exist is an error, not a crash.
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        QString error;
        QVERIFY2(plots->saveImage(dir.filePath("forces.png"), &error), qPrintable(error));
        const QImage picture(dir.filePath("forces.png"));
        QCOMPARE(picture.size(), view->size() * view->devicePixelRatio());
        QVERIFY(picture.pixelColor(picture.width() / 2, picture.height() / 2) != picture.pixelColor(2, 2) ||
                picture.pixelColor(picture.width() / 3, picture.height() / 3) != picture.pixelColor(2, 2));
        QVERIFY(!plots->saveImage(dir.filePath("no/such/folder/x.png"), &error));
        QVERIFY(!error.isEmpty());
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files), QStringList{QStringLiteral("forces.png")});

        // Reset clears the curves.
        w->action("Reset")->trigger();
        QCOMPARE(plots->curves()[0]->count(), 0);
        QVERIFY(std::isnan(plots->cursorTime()));
    }

    void eigenvaluesOfTheLastStabilityAnalysis() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"}) QVERIFY(w->applyDofSetting(s));
        PlotDock* plots = w->plots();
        plots->setQuantity(PlotDock::Quantity::Eigenvalues);
        QCOMPARE(plots->quantityBox()->currentIndex(), 4);
        QCOMPARE(plots->eigenvalueSeries().size(), 3);
        QCOMPARE(plots->eigenvalueSeries()[0]->count() + plots->eigenvalueSeries()[1]->count(), 0);
        QVERIFY(plots->curves().isEmpty());
        QVERIFY(w->equilibrate());  // F6: equilibrium, then its stability
        QScatterSeries* stable = plots->eigenvalueSeries()[0];
        QScatterSeries* unstable = plots->eigenvalueSeries()[1];
        // The seed's table: 4.105 and 0.762 unstable; -4.823, -6.415 +- 13.081i, -193.9 stable.
        QCOMPARE(unstable->count(), 2);
        QCOMPARE(stable->count(), 4);
        QVERIFY(std::abs(unstable->at(0).x() - 4.105) < 5e-3);
        QCOMPARE(unstable->at(0).y(), 0.0);
        bool pair = false;
        for (int i = 0; i < stable->count(); ++i)
            pair = pair || (std::abs(stable->at(i).x() + 6.415) < 5e-3 && std::abs(std::abs(stable->at(i).y()) - 13.081) < 5e-3);
        QVERIFY(pair);
        auto* real = qobject_cast<QValueAxis*>(plots->chart()->axes(Qt::Horizontal).front());
        QVERIFY(real->min() < -193.9 && real->max() > 4.105);
        // Back to the samples: the curves return, the points go.
        plots->setQuantity(PlotDock::Quantity::Positions);
        QCOMPARE(plots->curves().size(), 3);
        QVERIFY(plots->eigenvalueSeries().isEmpty());
    }

    void lockedDofsAreNotPlotted() {
        TestWindow w = openWindow();
        QVERIFY(w->session()->applyEdit("Lock link3rz", [](sinew::io::Document& doc) {
            return sinew::model::setDofLocked(doc, "link3rz", true);
        }));
        QCOMPARE(w->plots()->curves().size(), 2);
    }
};

QTEST_MAIN(PlotTest)
#include "PlotTest.moc"
