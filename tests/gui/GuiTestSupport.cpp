#include "GuiTestSupport.h"

#include <QCoreApplication>
#include <QTemporaryDir>
#include <QTest>

#include "MainWindow.h"
#include "ViewportWidget.h"

namespace sinew::testing {

QString isolateEnvironment() {
    static QTemporaryDir dir;
    qputenv("SINEW_PREFERENCES", (dir.path() + "/preferences.json").toUtf8());
    qputenv("XDG_CONFIG_HOME", (dir.path() + "/config").toUtf8());
    QCoreApplication::setOrganizationName(QStringLiteral("SinewTests"));
    QCoreApplication::setApplicationName(QStringLiteral("sinew-gui-tests"));
    return dir.path();
}

QString modelPath(const char* file) { return QStringLiteral(SINEW_MODELS "/") + QString::fromLatin1(file); }

TestWindow openWindow(const QString& path) {
    TestWindow t;
    t.prompts = std::make_shared<StubPrompts>();
    gui::MainWindowOptions options;
    options.prompts = t.prompts;
    options.restoreWindowState = false;
    t.window = std::make_unique<gui::MainWindow>(options);
    t.window->resize(1400, 900);
    t.window->show();
    if (!QTest::qWaitForWindowExposed(t.window.get())) qWarning("window not exposed");
    t.window->activateWindow();
    if (!path.isEmpty() && !t.window->openFile(path)) qWarning("cannot open %s", qPrintable(path));
    return t;
}

bool waitSettled(gui::ViewportWidget* viewport, int timeoutMs) {
    return QTest::qWaitFor([viewport] { return viewport->isSettled(); }, timeoutMs);
}

}  // namespace sinew::testing
