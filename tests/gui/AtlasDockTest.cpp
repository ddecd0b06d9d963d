// Tools -> Stability Atlas in the real window: a sweep computed through the dock is the
// library's atlas point for point, its picture has the heat map's colours where the cells
// are, Stop stops early, another model or closing the window while it runs is safe, and a
// click on a cell moves the Document there and equilibrates it as one undo step.
#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>
#include <QUndoStack>
#include <cmath>

#include "AtlasDock.h"
#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "sinew/analysis/StabilityAtlas.h"
#include "sinew/io/Document.h"
#include "sinew/render/HeatMap.h"

using namespace sinew;
using namespace sinew::gui;
using namespace sinew::testing;

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

AtlasDock* openAtlas(TestWindow& w) {
    QAction* a = w->action("StabilityAtlas");
    if (!a || !a->isEnabled()) return nullptr;
    a->trigger();
    AtlasDock* d = w->atlas();
    return d && d->isVisible() ? d : nullptr;
}

// One axis in the dock: the DOF, from and to (degrees) and N.
void setAxis(AtlasDock* d, int axis, const QString& dof, double from, double to, int n) {
    QComboBox* box = d->dofBox(axis);
    const int i = box->findData(dof);
    QVERIFY2(i >= 0, qPrintable(dof));
    box->setCurrentIndex(i);
    d->fromBox(axis)->setValue(from);
    d->toBox(axis)->setValue(to);
    d->countBox(axis)->setValue(n);
}

bool samePoint(const analysis::AtlasPoint& a, const analysis::AtlasPoint& b) {
    const bool sameRe =
        a.maxRealPart == b.maxRealPart || (std::isnan(a.maxRealPart) && std::isnan(b.maxRealPart));
    return a.computed == b.computed && a.status == b.status && sameRe && a.f == b.f &&
           a.unstableModes == b.unstableModes && a.posture == b.posture &&
           a.activations == b.activations && a.message == b.message;
}

QColor pictureAt(const AtlasDock* d, const QPointF& at) {
    const qreal dpr = d->picture().devicePixelRatio();
    return d->picture().pixelColor((at * dpr).toPoint());
}

QColor qcolor(const render::Color& c) {
    return QColor(render::toByte(c.r), render::toByte(c.g), render::toByte(c.b));
}

double dofPosition(const model::Model& m, const char* dof) {
    return m.dof(*m.findDof(dof)).position;
}

}  // namespace

class AtlasDockTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void sweepMatchesTheLibraryAndThePictureItsColours() {
        TestWindow w = openWindow();
        AtlasDock* d = openAtlas(w);
        QVERIFY(d);
        // The unlocked DOFs only, and "(none)" first on the second axis.
        QCOMPARE(d->dofBox(0)->count(), 3);
        QCOMPARE(d->dofBox(1)->count(), 4);
        QCOMPARE(d->dofBox(1)->currentData().toString(), QString());
        QCOMPARE(d->fromBox(0)->suffix(), QStringLiteral("°"));
        // A 3 x 3 grid: link1rz (y) from -80° to 80°, link2rz (x) from 0° to 90°; the muscles
        // hold the middle row only.
        setAxis(d, 0, "link1rz", -80, 80, 3);
        setAxis(d, 1, "link2rz", 0, 90, 3);
        QSignalSpy points(d, &AtlasDock::pointFinished), done(d, &AtlasDock::finished);
        bool firstWhileComputing = false;
        std::size_t computedAtFirst = 0;
        connect(d, &AtlasDock::pointFinished, this, [&] {
            if (points.count() != 1) return;
            firstWhileComputing = d->isComputing();
            for (const auto& p : d->atlas().points) computedAtFirst += p.computed;
        });
        QTest::mouseClick(d->computeButton(), Qt::LeftButton);
        QVERIFY(d->isComputing());
        QCOMPARE(d->computeButton()->text(), QStringLiteral("Stop"));
        QVERIFY(!d->dofBox(0)->isEnabled());  // the settings wait for the end
        QVERIFY(done.wait(120000));
        QVERIFY(!d->isComputing());
        QCOMPARE(d->computeButton()->text(), QStringLiteral("Compute"));
        // Filled in point by point: each one reported once, the first before the rest.
        QCOMPARE(points.count(), 9);
        QVERIFY(firstWhileComputing);
        QCOMPARE(computedAtFirst, std::size_t{1});
        QCOMPARE(d->progressBar()->value(), 9);
        QCOMPARE(d->progressBar()->maximum(), 9);

        // The library on the same Model, called directly.
        const std::vector<analysis::AtlasAxis> axes{{"link1rz", -80 * kDegree, 80 * kDegree, 3},
                                                    {"link2rz", 0 * kDegree, 90 * kDegree, 3}};
        const analysis::StabilityAtlas direct =
            analysis::computeStabilityAtlas(*w->session()->model(), axes);
        QVERIFY(direct.error.empty());
        const analysis::StabilityAtlas& a = d->atlas();
        QCOMPARE(a.points.size(), direct.points.size());
        QCOMPARE(a.computed, std::size_t{9});
        std::size_t solved = 0, infeasible = 0;
        for (std::size_t i = 0; i < a.points.size(); ++i) {
            QVERIFY2(samePoint(a.points[i], direct.points[i]), qPrintable(QString::number(i)));
            solved += a.points[i].solved();
            infeasible += !a.points[i].solved();
        }
        QCOMPARE(solved, std::size_t{3});
        QCOMPARE(infeasible, std::size_t{6});

        // The heat map: link2rz across, link1rz up, in degrees; each cell's centre pixel is
        // the colour the heat map gives its value (infeasible cells grey with their cross).
        const render::HeatMap& map = d->heatMap().map;
        QCOMPARE(QString::fromStdString(map.xLabel), QStringLiteral("link2rz (deg)"));
        QCOMPARE(QString::fromStdString(map.yLabel), QStringLiteral("link1rz (deg)"));
        QVERIFY(!d->picture().isNull());
        QCOMPARE(d->picture().size(), d->heatMapView()->size() * d->picture().devicePixelRatio());
        for (std::size_t i = 0; i < a.points.size(); ++i) {
            const QPointF c = d->cellCentre(i);
            QVERIFY(c.x() > 0 && c.y() > 0);
            const QColor got = pictureAt(d, c);
            if (a.points[i].solved()) {
                QCOMPARE(got, qcolor(render::heatMapColor(map, a.points[i].maxRealPart)));
            } else {
                QVERIFY2(got == QColor(115, 115, 120) || got == QColor(64, 64, 69),
                         qPrintable(got.name()));
            }
        }
        // Higher link1rz is higher up, higher link2rz further right.
        QVERIFY(d->cellCentre(0).y() > d->cellCentre(3).y());
        QVERIFY(d->cellCentre(0).x() < d->cellCentre(1).x());

        // Hovering a cell says what is there.
        for (std::size_t i : {std::size_t{4}, std::size_t{8}}) {
            QTest::mouseMove(d->heatMapView(), d->cellCentre(i).toPoint());
            QTRY_VERIFY(d->cellLabel()->text() == d->describe(i));
            const QString text = d->cellLabel()->text();
            QVERIFY2(text.startsWith(QStringLiteral("link1rz = ")), qPrintable(text));
            if (a.points[i].solved()) {
                QVERIFY2(text.contains(QStringLiteral("f = ")) && text.contains("max Re(λ) = "),
                         qPrintable(text));
                QVERIFY(text.contains(QString::number(a.points[i].maxRealPart, 'g', 4)));
            } else {
                QVERIFY(text.contains(QString::fromStdString(a.points[i].message)));
            }
        }
        QVERIFY(d->describe(4).startsWith(QStringLiteral("link1rz = 0°, link2rz = 45°: ")));
        qInfo("3 x 3 atlas: %zu solved, %zu not, %.2f s on %d threads", solved, infeasible,
              a.seconds, a.threads);
    }

    void stopStopsEarlyAndAnotherModelOrClosingWhileItRunsIsSafe() {
        // The sequel's model with delayed feedback: its stability analysis is the delay
        // equation's, about 0.2 s a posture, so 400 postures take a while.
        const QString feedback = modelPath("three_link_pendulum_feedback.nmcb");
        TestWindow w = openWindow(feedback);
        QVERIFY(waitSettled(w->viewport()));
        AtlasDock* d = openAtlas(w);
        QVERIFY(d);
        setAxis(d, 0, "link1rz", -60, 60, 400);
        QSignalSpy points(d, &AtlasDock::pointFinished), done(d, &AtlasDock::finished);
        auto stopAtFirst = connect(d, &AtlasDock::pointFinished, this, [&] {
            if (points.count() == 1) QTest::mouseClick(d->computeButton(), Qt::LeftButton);
        });
        QVERIFY(d->compute());
        QVERIFY(done.wait(120000));
        disconnect(stopAtFirst);
        const analysis::StabilityAtlas& a = d->atlas();
        QVERIFY2(
            a.stopped,
            qPrintable(
                QString("%1 of %2 in %3 s").arg(a.computed).arg(a.points.size()).arg(a.seconds)));
        QVERIFY(a.computed >= 1);
        QVERIFY2(a.computed < 20, qPrintable(QString::number(a.computed)));
        QCOMPARE(a.points.size(), std::size_t{400});
        QCOMPARE(d->computeButton()->text(), QStringLiteral("Compute"));
        QVERIFY(d->summary().contains(QStringLiteral("(stopped)")));
        // What it finished is the library's (a posture computed alone is the same).
        std::size_t first = 0;
        while (!a.points[first].computed) ++first;
        const double v = a.points[first].posture[0];
        const analysis::StabilityAtlas one =
            analysis::computeStabilityAtlas(*w->session()->model(), {{"link1rz", v, v, 1}});
        QVERIFY(samePoint(a.points[first], one.points[0]));
        // The cells not reached are blank and say so.
        std::size_t missing = 0;
        while (a.points[missing].computed) ++missing;
        QVERIFY(d->describe(missing).contains(QStringLiteral("not computed")));
        QCOMPARE(pictureAt(d, d->cellCentre(missing)), QColor(Qt::white));
        qInfo("stopped after %zu of 400 postures (%.2f s)", a.computed, a.seconds);

        // Another model while it runs: the worker is stopped and joined, the dock starts
        // afresh with the new model's DOFs.
        QVERIFY(d->compute());
        QTRY_VERIFY_WITH_TIMEOUT(points.count() >= static_cast<int>(a.computed) + 1, 60000);
        QVERIFY(d->isComputing());
        QVERIFY(w->openFile(modelPath("three_link_pendulum.nmcb")));
        QVERIFY(!d->isComputing());
        QVERIFY(d->atlas().points.empty());
        QVERIFY(d->picture().isNull());
        QCOMPARE(d->computeButton()->text(), QStringLiteral("Compute"));
        const int pointsSeen = points.count();
        QTest::qWait(300);  // nothing late from the old run arrives
        QCOMPARE(points.count(), pointsSeen);

        // Closing the window while it runs joins the worker (no crash, no thread left).
        QVERIFY(w->openFile(feedback));
        setAxis(d, 0, "link2rz", -60, 60, 400);
        QVERIFY(d->compute());
        QTRY_VERIFY_WITH_TIMEOUT(points.count() >= pointsSeen + 1, 60000);
        QVERIFY(d->isComputing());
        w.window.reset();
    }

    void clickingACellMovesThereAndEquilibratesAsOneUndoStep() {
        TestWindow w = openWindow();
        AtlasDock* d = openAtlas(w);
        QVERIFY(d);
        setAxis(d, 0, "link2rz", -10, 30, 5);
        QSignalSpy done(d, &AtlasDock::finished);
        QVERIFY(d->compute());
        QVERIFY(done.wait(120000));
        const analysis::StabilityAtlas& a = d->atlas();
        QCOMPARE(a.computed, std::size_t{5});
        std::size_t cell = 3;  // link2rz = 20°
        QVERIFY(a.points[cell].solved());
        const analysis::AtlasPoint point = a.points[cell];

        ModelSession* s = w->session();
        const std::string before = s->document()->toString();
        const int steps = s->undoStack()->count();
        const model::Model* m = s->model();
        const double link1 = dofPosition(*m, "link1rz"), link3 = dofPosition(*m, "link3rz");
        std::vector<double> synapsesBefore;
        for (const auto& n : m->neurons) synapsesBefore.push_back(n.synapse);

        QTest::mouseClick(d->heatMapView(), Qt::LeftButton, {}, d->cellCentre(cell).toPoint());
        QVERIFY2(w.prompts->errors.isEmpty(), qPrintable(w.prompts->errors.join('\n')));
        m = s->model();
        // At the posture, to the last bit; the other DOFs where they were.
        QCOMPARE(dofPosition(*m, "link2rz"), point.posture[0]);
        QCOMPARE(dofPosition(*m, "link1rz"), link1);
        QCOMPARE(dofPosition(*m, "link3rz"), link3);
        // Equilibrated: each muscle's neuron holds the activation F6 found there (the atlas's).
        int changed = 0;
        for (std::size_t k = 0; k < m->muscles.size(); ++k) {
            const auto& n = m->neurons[m->muscles[k].neuron];
            QVERIFY2(std::abs(n.synapse - point.activations[k]) < 1e-9,
                     qPrintable(QString("%1: %2 vs %3")
                                    .arg(QString::fromStdString(m->muscles[k].name))
                                    .arg(n.synapse)
                                    .arg(point.activations[k])));
            changed += std::abs(n.synapse - synapsesBefore[m->muscles[k].neuron]) > 1e-6;
        }
        QVERIFY(changed >= 3);
        // One undo step, named after the posture, and one Undo gives the file back exactly.
        QCOMPARE(s->undoStack()->count(), steps + 1);
        QCOMPARE(QString(w->action("Undo")->text()).remove('&'),
                 QStringLiteral("Undo Atlas Posture link2rz = 20°"));
        w->action("Undo")->trigger();
        QCOMPARE(s->document()->toString(), before);
        w->action("Redo")->trigger();
        QCOMPARE(dofPosition(*s->model(), "link2rz"), point.posture[0]);
        // A posture that cannot be set changes nothing and leaves no empty step behind.
        const std::string there = s->document()->toString();
        const int stepsThere = s->undoStack()->count();
        for (const QStringList& bad :
             {QStringList{"link9rz=0.1"}, QStringList{"link1rz=0.1", "link9rz=0.1"}}) {
            QVERIFY(!w->equilibrateAtPosture(bad, QStringLiteral("Atlas Posture x")));
            QCOMPARE(s->document()->toString(), there);  // link1rz put back too
            QCOMPARE(s->undoStack()->count(), stepsThere);
            QCOMPARE(s->undoStack()->index(), stepsThere);
            QVERIFY(!s->undoStack()->canRedo());
        }
        // The atlas stays for the next click.
        QCOMPARE(d->atlas().computed, std::size_t{5});
        // Without a model there is nothing to sweep.
        QVERIFY(w->closeModel());
        QVERIFY(!w->action("StabilityAtlas")->isEnabled());
        QVERIFY(d->atlas().points.empty());
        QCOMPARE(d->dofBox(0)->count(), 0);
        QVERIFY(!d->computeButton()->isEnabled());
        QVERIFY(!d->compute());
    }
};

QTEST_MAIN(AtlasDockTest)
#include "AtlasDockTest.moc"
