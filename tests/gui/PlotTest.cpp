// The plots dock: the samples against time, one curve per unlocked DOF or muscle, a cursor
// at the sample shown, and a click that shows the sample nearest its time.
#include <QAction>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineSeries>
#include <QListWidget>
#include <QCheckBox>
#include <QApplication>
#include <QScatterSeries>
#include <QSlider>
#include <QDir>
#include <QElapsedTimer>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>
#include <QValueAxis>
#include <cmath>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "PlotDock.h"
#include "session/SimulationController.h"
#include "sinew/model/DocumentEdits.h"

using namespace sinew::gui;
using namespace sinew::testing;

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
        // The plot and its legend beside it.
        QCOMPARE(picture.height(), qRound(view->height() * view->devicePixelRatio()));
        QVERIFY(picture.width() > view->width() * view->devicePixelRatio());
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

    // A run's curves grow a bounded number of times a second, each time in one piece: the
    // cost of a refresh grows with the samples so far, so refreshing per batch (or per point,
    // as QXYSeries::append(QList) does) made a long run slow the window down more and more.
    void curvesRedrawAFewTimesASecondWhileARunGoes() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(s));
        PlotDock* plots = w->plots();
        SimulationController* c = w->simulation();
        w->durationBox()->setValue(1.0);
        w->action("RealTime")->setChecked(true);  // about 100 batches of one sample
        QLineSeries* curve = plots->curves()[0];
        int added = 0, replaced = 0;
        connect(curve, &QXYSeries::pointAdded, curve, [&] { ++added; });
        connect(curve, &QXYSeries::pointsReplaced, curve, [&] { ++replaced; });
        QElapsedTimer wall;
        wall.start();
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        const qint64 ms = wall.elapsed();
        QCOMPARE(plots->curves()[0], curve);  // the same series all along
        QCOMPARE(curve->count(), 101);        // every sample, once the run has ended
        QCOMPARE(added, 0);
        qInfo("[measured] %d refreshes of a curve in %lld ms for %d samples", replaced, ms,
              curve->count());
        QVERIFY(replaced >= 2);
        QVERIFY2(replaced <= ms / 50 + 3, "at most one refresh per 50 ms, and the run's end");
    }

    void eigenvaluesOfTheLastStabilityAnalysis() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"}) QVERIFY(w->applyDofSetting(s));
        PlotDock* plots = w->plots();
        plots->setQuantity(PlotDock::Quantity::Eigenvalues);
        QCOMPARE(plots->quantityBox()->currentIndex(), 6);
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

    void coloursLegendTicksAndLabels() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(s));
        PlotDock* plots = w->plots();
        plots->show();
        plots->raise();
        SimulationController* c = w->simulation();
        w->durationBox()->setValue(0.5);
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        plots->setQuantity(PlotDock::Quantity::Forces);
        // Ten muscles: ten entries, ten colours far apart.
        QCOMPARE(plots->curves().size(), 10);
        QCOMPARE(plots->legend()->count(), 10);
        for (int i = 0; i < 10; ++i) {
            QCOMPARE(plots->legend()->item(i)->text(), plots->curves()[i]->name());
            QCOMPARE(plots->legend()->item(i)->checkState(), Qt::Checked);
            QCOMPARE(plots->curves()[i]->pen().color(), PlotDock::curveColor(i));
            for (int j = 0; j < i; ++j) {
                const QColor a = PlotDock::curveColor(i), b = PlotDock::curveColor(j);
                const int d = std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) +
                              std::abs(a.blue() - b.blue());
                QVERIFY2(d > 60,
                         qPrintable(QStringLiteral("colours %1 and %2 are alike").arg(i).arg(j)));
            }
        }
        for (int i = 10; i < PlotDock::kMaxCurves; ++i)
            for (int j = 0; j < i; ++j) QVERIFY(PlotDock::curveColor(i) != PlotDock::curveColor(j));
        // Round ticks, an axis that starts at 0 for forces, ends on ticks.
        auto nice = [](double step) {
            const double m = std::pow(10.0, std::floor(std::log10(step)));
            const double f = step / m;
            return std::abs(f - 1) < 1e-9 || std::abs(f - 2) < 1e-9 || std::abs(f - 5) < 1e-9 ||
                   std::abs(f - 10) < 1e-9;
        };
        QValueAxis* y = plots->verticalAxis();
        QCOMPARE(y->tickType(), QValueAxis::TicksDynamic);
        QVERIFY(nice(y->tickInterval()));
        QVERIFY(y->min() >= 0);
        const double ticks = (y->max() - y->min()) / y->tickInterval();
        QVERIFY(std::abs(ticks - std::round(ticks)) < 1e-6);
        QVERIFY(std::abs(y->min() / y->tickInterval() - std::round(y->min() / y->tickInterval())) <
                1e-6);
        QVERIFY(nice(plots->horizontalAxis()->tickInterval()));
        double highest = 0;
        int top = 0;
        for (int i = 0; i < 10; ++i)
            for (const QPointF& p : plots->curves()[i]->points())
                if (p.y() > highest) highest = p.y(), top = i;
        QVERIFY(y->max() >= highest && y->max() < highest + 2 * y->tickInterval());
        // The legend switches a curve off (the axis follows the others) and on again.
        QListWidgetItem* item = plots->legend()->item(top);
        item->setCheckState(Qt::Unchecked);
        QVERIFY(!plots->curves()[top]->isVisible());
        QVERIFY(y->max() < highest || highest == 0);
        // Rebuilding (another quantity and back) keeps the choice.
        plots->setQuantity(PlotDock::Quantity::Activations);
        plots->setQuantity(PlotDock::Quantity::Forces);
        QVERIFY(!plots->curves()[top]->isVisible());
        QCOMPARE(plots->legend()->item(top)->checkState(), Qt::Unchecked);
        plots->legend()->item(top)->setCheckState(Qt::Checked);
        QVERIFY(plots->curves()[top]->isVisible());
        // Axis titles fit beside and below the plot.
        for (auto q : {PlotDock::Quantity::Positions, PlotDock::Quantity::Velocities,
                       PlotDock::Quantity::Forces, PlotDock::Quantity::Activations}) {
            plots->setQuantity(q);
            QApplication::processEvents();
            const QFontMetrics fy(y->titleFont());
            QVERIFY2(fy.horizontalAdvance(y->titleText()) <= plots->chart()->plotArea().height(),
                     qPrintable(QStringLiteral("'%1' is %2 px, the plot %3 px high")
                                    .arg(y->titleText())
                                    .arg(fy.horizontalAdvance(y->titleText()))
                                    .arg(plots->chart()->plotArea().height())));
        }
        QCOMPARE(y->titleText(), QStringLiteral("activation"));
        plots->setQuantity(PlotDock::Quantity::Positions);
        QCOMPARE(y->titleText(), QStringLiteral("angle (°)"));
    }

    void againstAJointAngle() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(s));
        PlotDock* plots = w->plots();
        plots->show();
        plots->raise();
        SimulationController* c = w->simulation();
        w->durationBox()->setValue(0.3);
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        QVERIFY(!plots->setAbscissa(QStringLiteral("base1tx")));  // locked: not a choice
        QVERIFY(plots->setAbscissa(QStringLiteral("link1rz")));
        QCOMPARE(plots->abscissaBox()->currentText(), QStringLiteral("link1rz"));
        QCOMPARE(plots->horizontalAxis()->titleText(), QStringLiteral("link1rz (°)"));
        plots->setQuantity(PlotDock::Quantity::Forces);
        const auto& samples = c->samples();
        const int link1 = w->session()->simulation()->findDof("link1rz");
        QLineSeries* curve = plots->curves()[3];
        QCOMPARE(curve->count(), static_cast<int>(samples.size()));
        for (int i = 0; i < curve->count(); ++i) {
            QVERIFY(std::abs(curve->at(i).x() - samples[i].positions[link1] * 180 / M_PI) < 1e-9);
            QCOMPARE(curve->at(i).y(), samples[i].forces[3]);
        }
        // A click on a point shows that sample.
        QApplication::processEvents();
        const QPointF at = plots->chart()->mapToPosition(curve->at(17), curve);
        QCOMPARE(plots->sampleNearestPoint(at), 17);
        QTest::mouseClick(plots->chartView()->viewport(), Qt::LeftButton, {}, at.toPoint());
        QTRY_COMPARE(c->shownSample(), 17);
        QCOMPARE(plots->cursorTime(), samples[17].time);
        QVERIFY(plots->setAbscissa({}));
        QCOMPARE(plots->horizontalAxis()->titleText(), QStringLiteral("time (s)"));
    }

    void previousRunsAreOverlaid() {
        TestWindow w = openWindow();
        PlotDock* plots = w->plots();
        SimulationController* c = w->simulation();
        w->durationBox()->setValue(0.2);
        w->action("RealTime")->setChecked(false);
        std::vector<std::vector<sinew::dynamics::Sample>> runs;
        for (const char* angle : {"10deg", "20deg", "30deg", "40deg"}) {
            w->action("Reset")->trigger();
            QVERIFY(w->applyDofSetting(QStringLiteral("link1rz=") + angle));
            w->action("Run")->trigger();
            QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
            runs.push_back(c->samples());
        }
        // The current run drawn solid, the three before it dashed behind, newest first.
        QCOMPARE(int(c->pastRuns().size()), SimulationController::kPastRuns);
        QCOMPARE(plots->curves().size(), 3);
        QCOMPARE(plots->overlays().size(), 3 * 3);
        const int link1 = w->session()->simulation()->findDof("link1rz");
        QLineSeries* newest = nullptr;
        for (QLineSeries* s : plots->overlays())
            if (s->name() == QStringLiteral("link1rz (run −1)")) newest = s;
        QVERIFY(newest);
        QCOMPARE(newest->pen().style(), Qt::DashLine);
        QCOMPARE(newest->count(), static_cast<int>(runs[2].size()));
        QVERIFY(std::abs(newest->at(0).y() - 30.0) < 1e-9);
        QVERIFY(std::abs(newest->at(5).y() - runs[2][5].positions[link1] * 180 / M_PI) < 1e-9);
        QCOMPARE(newest->pen().color().rgb(), PlotDock::curveColor(0).rgb());
        // A hidden curve hides its overlays; the box hides them all.
        plots->setCurveVisible(QStringLiteral("link2rz"), false);
        QCOMPARE(plots->overlays().size(), 2 * 3);
        plots->overlayBox()->setChecked(false);
        QVERIFY(plots->overlays().isEmpty());
        plots->overlayBox()->setChecked(true);
        QCOMPARE(plots->overlays().size(), 2 * 3);
        // Another file: no past runs.
        QVERIFY(w->openFile(modelPath("three_link_pendulum.nmcb")));
        QVERIFY(c->pastRuns().empty());
        QVERIFY(plots->overlays().isEmpty());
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
