// The timeline and Replay: showing the samples of a run one by one, running on from one of
// them, and opening an .nmco file (written by `sinew simulate -o`) with its samples.
#include <QAction>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QProcess>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>
#include <cctype>
#include <cmath>

#include "GuiTestSupport.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "session/SimulationController.h"
#include "sinew/dynamics/Recording.h"

using namespace sinew;
using namespace sinew::gui;
using namespace sinew::testing;

namespace {

// `sinew simulate` of the ten-muscle model at 20 deg per joint into an .nmco file.
QString writeNmco(const QDir& dir, double duration) {
    const QString out = dir.filePath(QStringLiteral("run.nmco"));
    QProcess p;
    p.start(QStringLiteral(SINEW_CLI),
            {QStringLiteral("simulate"), modelPath(), QStringLiteral("--set"), QStringLiteral("link1rz=20deg"),
             QStringLiteral("--set"), QStringLiteral("link2rz=20deg"), QStringLiteral("--set"),
             QStringLiteral("link3rz=20deg"), QStringLiteral("--duration"), QString::number(duration),
             QStringLiteral("-o"), out});
    if (!p.waitForFinished(60000) || p.exitCode() != 0) return {};
    return out;
}

QByteArray contents(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

}  // namespace

class TimelineTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void scrubReplayAndRunOn() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"}) QVERIFY(w->applyDofSetting(s));
        SimulationController* c = w->simulation();
        QSlider* timeline = w->timeline();
        QVERIFY(!timeline->isEnabled());  // nothing to show yet
        QVERIFY(!w->action("Replay")->isEnabled());
        w->durationBox()->setValue(0.2);
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        const auto samples = c->samples();
        QCOMPARE(samples.size(), std::size_t(21));
        QVERIFY(timeline->isEnabled());
        QCOMPARE(timeline->maximum(), 20);
        QCOMPARE(timeline->value(), 20);
        QCOMPARE(c->shownSample(), 20);

        // Dragging the timeline puts the model in that sample's state.
        timeline->setValue(5);
        QCOMPARE(c->shownSample(), 5);
        QCOMPARE(c->time(), samples[5].time);
        QCOMPARE(w->timeLabel()->text().trimmed(), QStringLiteral("t = 0.050 s"));
        dynamics::Simulation* sim = w->session()->simulation();
        for (int i = 0; i < sim->dofCount(); ++i) {
            QCOMPARE(w->session()->positions()[i], samples[5].positions[i]);
            QCOMPARE(sim->velocity(i), samples[5].velocities[i]);
        }
        for (int m = 0; m < sim->muscleCount(); ++m)
            QVERIFY(std::abs(w->session()->snapshot().muscles[m].force - samples[5].forces[m]) < 1e-9);

        // Replay shows the rest (one sample per frame with real time off) and stops at the end.
        QVERIFY(w->action("Replay")->isEnabled());
        w->action("Replay")->trigger();
        QVERIFY(c->isReplaying());
        QVERIFY(w->action("Pause")->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(!c->isReplaying(), 20000);
        QCOMPARE(c->shownSample(), 20);
        QCOMPARE(timeline->value(), 20);
        QCOMPARE(c->time(), samples[20].time);

        // Running on from sample 10 drops the later samples and continues from there.
        timeline->setValue(10);
        w->log()->clear();
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        QVERIFY(w->log()->text().contains(QStringLiteral("continuing from t = 0.1 s: the 10 later samples are dropped")));
        QVERIFY(std::abs(c->time() - 0.3) < 1e-9);
        QCOMPARE(c->samples().size(), std::size_t(31));
        for (int k = 0; k <= 10; ++k) QCOMPARE(c->samples()[k].time, samples[k].time);
        QCOMPARE(c->samples()[10].positions, samples[10].positions);
    }

    void nmcoOpensWithItsSamples() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString path = writeNmco(QDir(dir.path()), 0.3);
        QVERIFY(!path.isEmpty());
        const QByteArray before = contents(path);
        io::Document doc;
        io::LoadError loadError;
        QVERIFY(doc.loadFile(path.toStdString(), &loadError));
        dynamics::Recording rec;
        std::string error;
        QVERIFY(dynamics::readDynamic(doc, rec, &error));
        QCOMPARE(rec.rows.size(), std::size_t(31));

        TestWindow w = openWindow(path);
        SimulationController* c = w->simulation();
        QCOMPARE(c->samples().size(), std::size_t(31));
        QCOMPARE(c->shownSample(), 0);  // the file's state is where the run began
        QVERIFY(w->timeline()->isEnabled());
        QCOMPARE(w->timeline()->maximum(), 30);
        QVERIFY(w->action("Replay")->isEnabled());
        QVERIFY(w->action("ExportResults")->isEnabled());
        QVERIFY(w->log()->text().contains(QStringLiteral("31 samples from t = 0 s to 0.3 s")));

        // The last sample: the state `sinew simulate` ended on.
        w->timeline()->setValue(30);
        const int link2 = w->session()->simulation()->findDof("link2rz");
        QCOMPARE(w->session()->positions()[link2], rec.rows[30][rec.column("link2rz")]);
        QVERIFY(std::abs(c->time() - 0.3) < 1e-12);

        // Replay in real time from the start: about 0.3 s of wall time.
        w->timeline()->setValue(0);
        QElapsedTimer clock;
        clock.start();
        w->action("Replay")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(!c->isReplaying(), 20000);
        QVERIFY2(clock.elapsed() >= 250, qPrintable(QString::number(clock.elapsed())));
        QCOMPARE(c->shownSample(), 30);

        // Reset goes back to the file's state and keeps its samples; showing them changed
        // neither the Document nor the file.
        w->action("Reset")->trigger();
        QCOMPARE(c->samples().size(), std::size_t(31));
        QCOMPARE(c->time(), 0.0);
        QVERIFY(!w->session()->isModified());
        QCOMPARE(contents(path), before);
    }

    void runFromAStateOutsideTheSamplesStartsAfresh() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString path = writeNmco(QDir(dir.path()), 0.05);
        QVERIFY(!path.isEmpty());
        // Samples that do not start at the file's state (t = 0): recorded from elsewhere.
        QByteArray text = contents(path);
        const int at = text.indexOf("<Samples>");
        QVERIFY(at > 0);
        int first = at + 9;
        while (std::isspace(static_cast<unsigned char>(text[first]))) ++first;
        QCOMPARE(text[first], '0');
        text.replace(first, 1, "-0.005");
        {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write(text);
        }
        TestWindow w = openWindow(path);
        SimulationController* c = w->simulation();
        QCOMPARE(c->samples().size(), std::size_t(6));
        QCOMPARE(c->shownSample(), -1);  // the state shown is none of them
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();  // the file's 1 s (editing the duration would reset)
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        QVERIFY(w->log()->text().contains(QStringLiteral("the 6 samples shown before are dropped")));
        QCOMPARE(c->samples().size(), std::size_t(101));  // 0 … 1 s: a record of this run alone
        QCOMPARE(c->samples().front().time, 0.0);
    }

    void nmcoThatDoesNotFitTheModelIsOpenedWithoutSamples() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString path = writeNmco(QDir(dir.path()), 0.05);
        QVERIFY(!path.isEmpty());
        QByteArray text = contents(path);
        QVERIFY(text.contains("link2rz_velocity"));
        text.replace("link2rz_velocity", "somethingelse");
        {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write(text);
        }
        TestWindow w = openWindow(path);
        QVERIFY(w->session()->hasModel());  // the model itself is fine
        QVERIFY(w->simulation()->samples().empty());
        QVERIFY(!w->timeline()->isEnabled());
        QVERIFY(!w->action("Replay")->isEnabled());
        QVERIFY(w->log()->text().contains(QStringLiteral("do not fit this model (the samples have no column 'link2rz_velocity')")));
    }
};

QTEST_MAIN(TimelineTest)
#include "TimelineTest.moc"
