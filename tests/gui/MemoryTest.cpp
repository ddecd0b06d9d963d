// No resource grows with use: the window after twenty runs holds the memory it held after
// two (issue 13: every Run kept about 20 MB, 1.5 GB after an hour's work).
#include <QAction>
#include <QDoubleSpinBox>
#include <QFile>
#include <QTest>
#include <malloc.h>

// gcc says __SANITIZE_ADDRESS__, clang __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
#define SINEW_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SINEW_TEST_ASAN 1
#endif
#endif

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "session/SimulationController.h"
#include "ViewportWidget.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

// Resident memory of this process (kB), from /proc/self/status.
long residentKb() {
    QFile f(QStringLiteral("/proc/self/status"));
    if (!f.open(QIODevice::ReadOnly)) return -1;
    for (const QByteArray& line : f.readAll().split('\n'))
        if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ').value(0).toLong();
    return -1;
}

long heapKb() {
    const struct mallinfo2 m = mallinfo2();
    return static_cast<long>((m.uordblks + m.hblkhd) / 1024);
}

}  // namespace

class MemoryTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void twentyRunsHoldTheMemoryOfTwo() {
#ifdef SINEW_TEST_ASAN
        // AddressSanitizer keeps freed memory resident in its quarantine (256 MB by default)
        // and replaces malloc, so neither number means here what it means in a normal
        // build; LeakSanitizer checks this build for leaks instead.
        QSKIP("resident memory is not comparable under AddressSanitizer");
#endif
        TestWindow w = openWindow();
        for (const char* s : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(s));
        SimulationController* c = w->simulation();
        w->action("RealTime")->setChecked(false);
        QCOMPARE(c->duration(), 1.0);
        // One Run + Reset as a user does it: the view animates fast frames while it runs and
        // draws a full-quality one when it settles.
        auto cycle = [&] {
            w->action("Run")->trigger();
            QTRY_COMPARE_WITH_TIMEOUT(c->state(), SimulationController::State::Finished, 60000);
            QVERIFY(waitSettled(w->viewport()));
            w->action("Reset")->trigger();
            QVERIFY(waitSettled(w->viewport()));
            QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        };
        for (int i = 0; i < 2; ++i) cycle();
        const long rss2 = residentKb(), heap2 = heapKb();
        QVERIFY(rss2 > 0);
        for (int i = 2; i < 20; ++i) cycle();
        const long rss20 = residentKb(), heap20 = heapKb();
        qInfo("after 2 runs: %ld kB resident, %ld kB heap; after 20: %ld kB, %ld kB", rss2, heap2,
              rss20, heap20);
        // A leak of even 1 MB a run would show as 18 MB.
        QVERIFY2(heap20 - heap2 < 8 * 1024,
                 qPrintable(QStringLiteral("heap grew by %1 kB").arg(heap20 - heap2)));
        QVERIFY2(rss20 - rss2 < 16 * 1024,
                 qPrintable(QStringLiteral("resident memory grew by %1 kB").arg(rss20 - rss2)));
    }
};

QTEST_MAIN(MemoryTest)
#include "MemoryTest.moc"
