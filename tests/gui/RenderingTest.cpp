// Preferences applied live to the 3-D view, and Export Screenshot giving the same pixels as
// `sinew render` of the same state and preferences.
#include <QAction>
#include <QApplication>
#include <QFile>
#include <QWheelEvent>
#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>

#include "ColorButton.h"
#include "FrameRenderer.h"
#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "PreferencesDialog.h"
#include "PreferencesStore.h"
#include "session/SimulationController.h"
#include "ViewportWidget.h"
#include "sinew/render/Png.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

// Pixels of the current frame that show a muscle (by the renderer's object ids).
std::vector<QPoint> musclePixels(ViewportWidget* v) {
    const QSize s = v->frameSize();
    const std::vector<int> ids = v->renderer()->objectIds(v->scene(), v->camera(), s.width(), s.height());
    std::vector<QPoint> out;
    for (int i = 0; i < static_cast<int>(ids.size()); ++i)
        if (ids[i] >= 0 && v->scene().objects[ids[i]].kind == sinew::render::SceneObjectKind::Muscle)
            out.emplace_back(i % s.width(), i / s.width());
    return out;
}

int countColor(const QImage& frame, const std::vector<QPoint>& pixels, QRgb color) {
    int n = 0;
    for (const QPoint& p : pixels) n += (frame.pixel(p) & 0xFFFFFF) == (color & 0xFFFFFF);
    return n;
}

}  // namespace

class RenderingTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void musclePreferenceChangesPixels() {
        TestWindow w = openWindow();
        ViewportWidget* v = w->viewport();
        QVERIFY(waitSettled(v));
        const std::vector<QPoint> muscles = musclePixels(v);
        QVERIFY(muscles.size() > 200);
        const QImage before = v->frame();
        QCOMPARE(before.size(), v->frameSize());

        PreferencesDialog dialog(w->preferences(), w.window.get());
        dialog.show();
        QCOMPARE(dialog.tabs()->tabText(0), QStringLiteral("Rendering"));
        QVERIFY(dialog.findChild<QWidget*>("Muscles"));
        const quint64 frames = v->frameCount();
        dialog.muscleColor()->setColor({0.0, 0.0, 1.0});  // what the colour picker hands back
        QCOMPARE(w->preferences()->preferences().muscleColor, (sinew::render::Color{0, 0, 1}));
        QTRY_VERIFY_WITH_TIMEOUT(v->frameCount() > frames && v->isSettled(), 60000);
        const QImage after = v->frame();
        const int blueBefore = countColor(before, muscles, qRgb(0, 0, 255));
        const int blueAfter = countColor(after, muscles, qRgb(0, 0, 255));
        QVERIFY2(blueAfter > int(muscles.size()) / 3 && blueBefore == 0,
                 qPrintable(QString("%1 of %2 muscle pixels blue (before: %3)").arg(blueAfter).arg(muscles.size()).arg(blueBefore)));
        // Live, but not written until OK.
        QVERIFY(!QFile::exists(w->preferences()->path()));
        dialog.accept();
        QFile file(w->preferences()->path());
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject rendering = QJsonDocument::fromJson(file.readAll()).object().value("Rendering").toObject();
        QVERIFY2(!rendering.isEmpty(), "no Rendering object in the preferences file");
        bool found = false;
        for (auto it = rendering.begin(); it != rendering.end(); ++it)
            if (it.key().compare("MuscleColor", Qt::CaseInsensitive) == 0) found = true;
        QVERIFY(found);
        // A new window (and the CLI) reads them back.
        PreferencesStore again(w->preferences()->path());
        QCOMPARE(again.preferences().muscleColor, (sinew::render::Color{0, 0, 1}));
    }

    void preferencesCancelRestores() {
        TestWindow w = openWindow();
        const sinew::render::RenderPreferences original = w->preferences()->preferences();
        PreferencesDialog dialog(w->preferences(), w.window.get());
        dialog.show();
        // The seed's steps: force colouring from red to cyan over 0..40 N.
        dialog.muscleColor()->setColor({1, 0, 0});
        dialog.saturatedForceColor()->setColor({0, 1, 1});
        dialog.saturatedForceEnabled()->setChecked(true);
        dialog.lowForceSaturation()->setValue(0);
        dialog.highForceSaturation()->setValue(40);
        const auto& live = w->preferences()->preferences();
        QVERIFY(live.saturatedForceColor.enabled);
        QCOMPARE(live.saturatedForceColor.color, (sinew::render::Color{0, 1, 1}));
        QCOMPARE(live.highForceSaturation, 40.0);
        // One saturation colour at a time.
        dialog.saturatedActivationEnabled()->setChecked(true);
        QVERIFY(!dialog.saturatedForceEnabled()->isChecked());
        QVERIFY(w->preferences()->preferences().saturatedActivationColor.enabled);
        QVERIFY(!w->preferences()->preferences().saturatedForceColor.enabled);
        dialog.reject();
        QVERIFY(w->preferences()->preferences() == original);
    }

    void cameraOrbitPanZoomAndNamedViews() {
        TestWindow w = openWindow();
        ViewportWidget* v = w->viewport();
        QVERIFY(waitSettled(v));
        QCOMPARE(v->viewName(), QStringLiteral("default"));
        const sinew::render::Camera start = v->camera();
        const QPoint centre = v->rect().center();
        // Left drag orbits.
        QTest::mousePress(v, Qt::LeftButton, {}, centre);
        QTest::mouseMove(v, centre + QPoint(40, 0));
        QTest::mouseMove(v, centre + QPoint(80, 20));
        QTest::mouseRelease(v, Qt::LeftButton, {}, centre + QPoint(80, 20));
        QVERIFY(v->camera().azimuthDegrees < start.azimuthDegrees - 10);
        QVERIFY(v->camera().elevationDegrees > start.elevationDegrees);
        QCOMPARE(v->viewName(), QString());
        QCOMPARE(v->highlight(), QString());  // a drag is not a pick
        // Right drag pans.
        const Eigen::Vector2d pan = v->camera().pan;
        QTest::mousePress(v, Qt::RightButton, {}, centre);
        QTest::mouseMove(v, centre + QPoint(30, 30));
        QTest::mouseRelease(v, Qt::RightButton, {}, centre + QPoint(30, 30));
        QVERIFY((v->camera().pan - pan).norm() > 1e-4);
        // The wheel zooms in.
        const double distance = v->camera().distance;
        QWheelEvent wheel(QPointF(centre), v->mapToGlobal(QPointF(centre)), QPoint(), QPoint(0, 120), Qt::NoButton,
                          Qt::NoModifier, Qt::NoScrollPhase, false);
        QApplication::sendEvent(v, &wheel);
        QVERIFY(v->camera().distance < distance);
        // A new frame follows the camera.
        QVERIFY(waitSettled(v));
        // View -> Front: the named view, framed.
        w->action("View_front")->trigger();
        QCOMPARE(v->viewName(), QStringLiteral("front"));
        QCOMPARE(v->camera().azimuthDegrees, 0.0);
        QCOMPARE(v->camera().elevationDegrees, 0.0);
        QVERIFY(waitSettled(v));
    }

    void zoomIsLimitedAndTheModelIsFramedAgain() {
        TestWindow w = openWindow();
        ViewportWidget* v = w->viewport();
        QVERIFY(waitSettled(v));
        const QSize size = v->frameSize();
        // The whole model is in the picture: every corner of its bounds projects inside.
        auto framed = [&] {
            const auto& s = v->scene();
            for (int c = 0; c < 8; ++c) {
                const Eigen::Vector3d p(c & 1 ? s.modelMax.x() : s.modelMin.x(),
                                        c & 2 ? s.modelMax.y() : s.modelMin.y(),
                                        c & 4 ? s.modelMax.z() : s.modelMin.z());
                const Eigen::Vector3d q = v->camera().project(p, size.width(), size.height());
                if (q.z() <= 0 || q.x() < 0 || q.y() < 0 || q.x() > size.width() ||
                    q.y() > size.height())
                    return false;
            }
            return true;
        };
        QVERIFY(framed());  // on open
        const QPoint centre = v->rect().center();
        auto wheel = [&](int clicks) {
            for (int i = 0; i < std::abs(clicks); ++i) {
                QWheelEvent e(QPointF(centre), v->mapToGlobal(QPointF(centre)), QPoint(),
                              QPoint(0, clicks > 0 ? 120 : -120), Qt::NoButton, Qt::NoModifier,
                              Qt::NoScrollPhase, false);
                QApplication::sendEvent(v, &e);
            }
        };
        // 100 clicks in stop at the limit, outside the model; 100 out stop while it is visible.
        const double fit = v->camera().distance;
        wheel(100);
        QVERIFY(std::abs(v->camera().distance - v->minimumDistance()) < 1e-9);
        QVERIFY(v->camera().distance > 0.1 * fit);
        const auto& s = v->scene();
        const double radius = 0.5 * (s.modelMax - s.modelMin).norm();
        QVERIFY2(v->camera().distance > 0.5 * radius, "the camera is inside the model");
        wheel(-100);
        QVERIFY(std::abs(v->camera().distance - v->maximumDistance()) < 1e-9);
        QVERIFY(v->camera().distance < 10 * fit);
        // View -> Frame All (Ctrl+0) from anywhere, keeping the direction.
        QTest::mousePress(v, Qt::RightButton, {}, centre);
        QTest::mouseMove(v, centre + QPoint(300, 200));
        QTest::mouseRelease(v, Qt::RightButton, {}, centre + QPoint(300, 200));
        QTest::mousePress(v, Qt::LeftButton, {}, centre);
        QTest::mouseMove(v, centre + QPoint(60, 10));
        QTest::mouseRelease(v, Qt::LeftButton, {}, centre + QPoint(60, 10));
        const double azimuth = v->camera().azimuthDegrees;
        wheel(30);
        w->action("FrameAll")->trigger();
        QVERIFY(framed());
        QCOMPARE(v->camera().azimuthDegrees, azimuth);
        // Reset frames the model too, after a fall.
        for (const char* set : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(set));
        w->action("RealTime")->setChecked(false);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(w->simulation()->state(), SimulationController::State::Finished,
                                  60000);
        wheel(40);
        QVERIFY(!framed());
        w->action("Reset")->trigger();
        QVERIFY(framed());
        // F in the view does the same.
        wheel(40);
        v->setFocus();
        QTest::keyClick(v, Qt::Key_F);
        QVERIFY(framed());
        QVERIFY(waitSettled(v));
    }

    void screenshotMatchesSinewRender() {
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"}) QVERIFY(w->applyDofSetting(s));
        QVERIFY(w->equilibrate());
        // Colour by force so the equilibrium shows; write the preferences both sides read.
        sinew::render::RenderPreferences p = w->preferences()->preferences();
        p.muscleColor = {1, 0, 0};
        p.saturatedForceColor = {true, {0, 1, 1}};
        p.saturatedActivationColor.enabled = false;
        p.lowForceSaturation = 0;
        p.highForceSaturation = 40;
        w->preferences()->setPreferences(p);
        QVERIFY(w->preferences()->save());
        QVERIFY(w->viewport()->setNamedView("default"));

        QTemporaryDir dir;
        const QString gui = dir.filePath("gui.png");
        QString error;
        QVERIFY2(w->exportScreenshot(gui, QSize(640, 360), &error), qPrintable(error));
        QImage shot(gui);
        QCOMPARE(shot.size(), QSize(640, 360));
        sinew::render::Image guiImage;
        QVERIFY(sinew::render::readPng(gui.toStdString(), guiImage));

        // The same picture from the command line: same file, posture, equilibration, view.
        const QString cli = dir.filePath("cli.png");
        QProcess sinew;
        sinew.start(SINEW_CLI, {"render", modelPath(), "-o", cli, "--width", "640", "--height", "360",
                                "--set", "link1rz=20deg", "--set", "link2rz=20deg", "--set", "link3rz=20deg",
                                "--equilibrate", "--view", "default", "--preferences", w->preferences()->path()});
        QVERIFY(sinew.waitForFinished(120000));
        QVERIFY2(sinew.exitCode() == 0, sinew.readAllStandardError().constData());
        sinew::render::Image cliImage;
        QVERIFY(sinew::render::readPng(cli.toStdString(), cliImage));
        QCOMPARE(cliImage.width, 640);
        QCOMPARE(cliImage.height, 360);
        std::size_t differing = 0;
        for (std::size_t i = 0; i < guiImage.pixels.size(); ++i) differing += guiImage.pixels[i] != cliImage.pixels[i];
        QVERIFY2(differing == 0, qPrintable(QString("%1 bytes differ").arg(differing)));

        // A moved camera is exported as seen (any size).
        sinew::render::Camera c = w->viewport()->camera();
        c.azimuthDegrees += 30;
        w->viewport()->setCamera(c);
        QVERIFY(w->exportScreenshot(dir.filePath("orbit.png"), QSize(300, 500)));
        QCOMPARE(QImage(dir.filePath("orbit.png")).size(), QSize(300, 500));
        QVERIFY(!w->exportScreenshot(dir.filePath("no/such/folder/x.png"), QSize(10, 10), &error));
        QVERIFY(!error.isEmpty());
    }
};

QTEST_MAIN(RenderingTest)
#include "RenderingTest.moc"
