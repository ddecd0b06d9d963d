// Pushing with the mouse: Ctrl+drag on a body during a run pulls it with a spring to the
// cursor (real QMouseEvents on the offscreen platform, a real run on the worker thread).
// The push changes the motion, is drawn as an arrow, is named in the status bar, and is
// recorded in the samples only while the mouse drags; its recorded impulse is the change of
// momentum of a free body, and a replay draws it again.
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <fstream>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "session/SimulationController.h"
#include "ViewportWidget.h"
#include "sinew/dynamics/Recording.h"
#include "sinew/render/Scene.h"

using namespace sinew;
using namespace sinew::gui;
using namespace sinew::testing;

namespace {

constexpr double kBoxMass = 2;

// The run must outlast the drag. Under the sanitizers everything takes 3-5 times longer
// (the eight mouse moves and the checks after them took over 1.4 s), so the run is longer.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
constexpr bool kSanitized = __has_feature(address_sanitizer);
#else
constexpr bool kSanitized = false;
#endif
constexpr int kRunMs = kSanitized ? 6000 : 1500;
constexpr std::size_t kSamples = kRunMs + 1;  // one a millisecond, both ends

// A 2 kg box that slides freely in x and y (rotations locked), in zero gravity, sampled
// every millisecond for kRunMs. Its centre of mass 0.2 m above its origin makes it a 0.4 m
// rod in the view.
QString writeFreeBox(const QTemporaryDir& dir) {
    const QString path = dir.filePath(QStringLiteral("box.nmcb"));
    std::ofstream out(path.toStdString());
    auto dof = [](const char* name, const char* type, const char* axis, bool locked) {
        return std::string("<DegreeOfFreedom Name=\"") + name + "\" Type=\"" + type + "\"><Axis>" +
               axis + "</Axis><Locked>" + (locked ? "true" : "false") +
               "</Locked></DegreeOfFreedom>";
    };
    out << "<NeuromechanicFile><Parameters><SimulationDuration>" << kRunMs / 1000.0
        << "</SimulationDuration>"
           "<OutputInterval>0.001</OutputInterval></Parameters>"
           "<Environment><Gravity>0 0 0</Gravity></Environment><Bodies>"
           "<RigidBody Name=\"box\"><Mass>2</Mass><CenterOfMass>0 0.2 0</CenterOfMass>"
           "<Inertia>0.02 0.03 0.04 0 0 0</Inertia>"
        << dof("tx", "Translation", "1 0 0", false) << dof("ty", "Translation", "0 1 0", false)
        << dof("rz", "Rotation", "0 0 1", true) << "</RigidBody></Bodies></NeuromechanicFile>\n";
    return path;
}

int pushArrowPrimitives(const render::Scene& s) {
    int n = 0;
    for (const auto& p : s.primitives)
        n += p.role == render::PrimitiveRole::Load && p.color == render::kPushArrowColor;
    return n;
}

}  // namespace

class PushTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void ctrlDragPushesTheRunningModel() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        TestWindow w = openWindow(writeFreeBox(dir));
        QVERIFY(w->session()->hasModel());
        SimulationController* c = w->simulation();
        ViewportWidget* v = w->viewport();
        QVERIFY(w->viewport()->setNamedView(QStringLiteral("front")));
        QVERIFY(waitSettled(v));
        const QPoint centre =
            v->widgetPosition(w->session()->snapshot().bodies[0].centerOfMass).toPoint();
        QCOMPARE(v->objectAt(centre), QStringLiteral("box"));

        // Without a run Ctrl+drag is an orbit, not a push.
        QTest::mousePress(v, Qt::LeftButton, Qt::ControlModifier, centre);
        QVERIFY(!v->isPushing());
        QTest::mouseRelease(v, Qt::LeftButton, Qt::ControlModifier, centre);
        QVERIFY(v->setNamedView(QStringLiteral("front")));

        QVERIFY(c->realTime());
        w->action("Run")->trigger();
        QVERIFY(c->isRunning());
        QTRY_VERIFY_WITH_TIMEOUT(c->time() > 0.1, 20000);
        const double pressedAt = c->time();
        QTest::mousePress(v, Qt::LeftButton, Qt::ControlModifier, centre);
        QVERIFY(v->isPushing());
        QVERIFY(c->isPushing());
        for (int dx = 10; dx <= 80; dx += 10) {  // right and a little up, then held
            QTest::mouseMove(v, centre + QPoint(dx, -dx / 4));
            QTest::qWait(15);
        }
        // Drawn as an arrow and named in the status bar while it acts.
        QTRY_VERIFY_WITH_TIMEOUT(pushArrowPrimitives(v->scene()) == 2, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(
            w->statusBar()->currentMessage().contains(QStringLiteral("mouse push")), 5000);
        QTest::qWait(250);
        QVERIFY(c->isRunning());
        const double releasedAt = c->time();
        QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, centre + QPoint(80, -20));
        QVERIFY(!v->isPushing());
        QVERIFY(!c->isPushing());
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        QTRY_VERIFY_WITH_TIMEOUT(pushArrowPrimitives(v->scene()) == 0, 5000);

        const std::vector<dynamics::Sample> samples = c->samples();
        QCOMPARE(samples.size(), kSamples);
        // Nonzero in one block, from after the press to about the release (the worker takes
        // the mouse at its next output interval; the view shows a sample or two behind it).
        int first = -1, last = -1;
        for (int i = 0; i < static_cast<int>(samples.size()); ++i)
            if (samples[i].pushForce.squaredNorm() > 0) {
                if (first < 0) first = i;
                QVERIFY2(last < 0 || last == i - 1, "the push is recorded in one block");
                last = i;
            }
        QVERIFY(first > 0);
        QVERIFY(last < static_cast<int>(samples.size()) - 1);
        qInfo(
            "[measured] push recorded from t = %.3f to %.3f s; the view showed t = %.3f at "
            "the press and %.3f at the release",
            samples[first].time, samples[last].time, pressedAt, releasedAt);
        QVERIFY(samples[first].time >= pressedAt);
        QVERIFY(samples[last].time >= releasedAt - 1e-9);
        QVERIFY(samples[last].time <= releasedAt + 0.15);
        QVERIFY(samples[last].time - samples[first].time > 0.2);
        // The cursor went right and up: so did the pull at its strongest (in the front view,
        // x right, y up; later the damper brakes the box as it nears the cursor).
        int peak = first;
        for (int i = first; i <= last; ++i)
            if (samples[i].pushForce.norm() > samples[peak].pushForce.norm()) peak = i;
        qInfo("[measured] peak push %.3f N at t = %.3f s", samples[peak].pushForce.norm(),
              samples[peak].time);
        QVERIFY(samples[peak].pushForce.x() > 0);
        QVERIFY(samples[peak].pushForce.y() > 0);
        QVERIFY(samples[peak].pushForce.x() > 2 * samples[peak].pushForce.y());
        // Its point is on the box (it slides, so the point moves with its origin).
        const Eigen::Vector3d offset0 =
            samples[first].pushPoint -
            Eigen::Vector3d(samples[first].positions[0], samples[first].positions[1], 0);
        const Eigen::Vector3d offset1 =
            samples[last].pushPoint -
            Eigen::Vector3d(samples[last].positions[0], samples[last].positions[1], 0);
        QVERIFY((offset0 - offset1).norm() < 1e-9);

        // Impulse = change of momentum. A sample holds the force at its time under the cursor
        // position of the interval before it; the worker takes a new cursor position at the
        // start of an interval, where the force jumps. The force just after that jump follows
        // from the documented spring, F = k (target - p) - c v with k = m (2 pi 1 Hz)^2 and
        // c = 2 m (2 pi 1 Hz): the interval's target is p + (F + c v) / k at its end (the box
        // does not turn, so its point moves with its origin). The trapezoid of the two ends
        // of every interval is then exact to far below the tolerance; the rectangle of the
        // recorded values alone would miss half an interval of every jump (about 2 % here).
        const double omega = 2 * 3.14159265358979323846 * dynamics::Simulation::kPushFrequency;
        const double k = kBoxMass * omega * omega, damping = 2 * kBoxMass * omega;
        auto origin = [&](size_t i) {
            return Eigen::Vector3d(samples[i].positions[0], samples[i].positions[1], 0);
        };
        auto velocity = [&](size_t i) {
            return Eigen::Vector3d(samples[i].velocities[0], samples[i].velocities[1], 0);
        };
        Eigen::Vector3d impulse = Eigen::Vector3d::Zero(), rectangle = Eigen::Vector3d::Zero();
        for (size_t i = 1; i < samples.size(); ++i) {
            const double dt = samples[i].time - samples[i - 1].time;
            const Eigen::Vector3d end = samples[i].pushForce;
            Eigen::Vector3d start = Eigen::Vector3d::Zero();
            if (end.squaredNorm() > 0) {
                const Eigen::Vector3d target =
                    samples[i].pushPoint + (end + damping * velocity(i)) / k;
                const Eigen::Vector3d before = samples[i].pushPoint - (origin(i) - origin(i - 1));
                start = k * (target - before) - damping * velocity(i - 1);
            }
            impulse += 0.5 * (start + end) * dt;
            rectangle += end * dt;
        }
        const Eigen::Vector3d momentum = kBoxMass * (velocity(samples.size() - 1) - velocity(0));
        qInfo(
            "[measured] impulse (%.6f, %.6f) N s (the rectangle of the samples: %.6f, %.6f), "
            "change of momentum (%.6f, %.6f) kg m/s",
            impulse.x(), impulse.y(), rectangle.x(), rectangle.y(), momentum.x(), momentum.y());
        QVERIFY(momentum.norm() > 0.05);
        QVERIFY((impulse - momentum).norm() < 5e-4 * momentum.norm());
        const double pushedX = samples.back().positions[0];
        QVERIFY(pushedX > 0.01);

        // The export holds the push's columns; read back, the samples have it.
        const dynamics::Recording rec = c->recording();
        const int col = rec.column("mouse_push_value");
        QVERIFY(col >= 0);
        QVERIFY(rec.column("mouse_push_fx") >= 0 && rec.column("mouse_push_z") >= 0);
        QCOMPARE(rec.rows[first][col], samples[first].pushForce.norm());
        QCOMPARE(rec.rows[first - 1][col], 0.0);
        std::vector<dynamics::Sample> back;
        std::string why;
        QVERIFY(dynamics::samplesFromRecording(*w->session()->model(), rec, back, &why));
        QVERIFY(back[last].pushForce == samples[last].pushForce);
        QVERIFY(back[last].pushPoint == samples[last].pushPoint);

        // A replay draws it where it was recorded, and not elsewhere.
        c->showSample((first + last) / 2);
        QTRY_VERIFY_WITH_TIMEOUT(pushArrowPrimitives(v->scene()) == 2, 5000);
        QVERIFY(w->statusBar()->currentMessage().contains(QStringLiteral("mouse push")));
        c->showSample(first - 1);
        QTRY_VERIFY_WITH_TIMEOUT(pushArrowPrimitives(v->scene()) == 0, 5000);

        // The same run without the mouse: the box stays where it was.
        w->action("Reset")->trigger();
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
        QCOMPARE(c->samples().size(), kSamples);
        QCOMPARE(c->samples().back().positions[0], 0.0);
        QCOMPARE(c->samples().back().pushForce.norm(), 0.0);
        QCOMPARE(c->recording().column("mouse_push_value"), -1);  // no push, no columns
        QVERIFY(std::abs(pushedX - c->samples().back().positions[0]) > 0.01);
    }
};

QTEST_MAIN(PushTest)
#include "PushTest.moc"
