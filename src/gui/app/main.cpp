// sinew-gui [FILE]: the Sinew desktop application.
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QMessageBox>
#include <QTimer>
#include <cstdio>
#include <exception>

#include "../MainWindow.h"
#include "../UserPrompts.h"
#include "../ViewportWidget.h"
#include "sinew/Version.h"

namespace {

// Qt cannot carry an exception through its event loop: one that escapes a slot or an event
// handler (a library's, say) is caught here and reported, and the application goes on, so
// unsaved edits are not lost with a crash.
class GuardedApplication : public QApplication {
public:
    using QApplication::QApplication;
    bool notify(QObject* receiver, QEvent* event) override {
        try {
            return QApplication::notify(receiver, event);
        } catch (const std::exception& e) {
            report(QString::fromUtf8(e.what()));
        } catch (...) {
            report(QStringLiteral("an unknown exception"));
        }
        return false;
    }

private:
    static void report(const QString& what) {
        std::fprintf(stderr, "sinew-gui: internal error: %s\n", qPrintable(what));
        QTimer::singleShot(0, [what] {
            QMessageBox::critical(
                nullptr, QStringLiteral("Sinew"),
                QStringLiteral("Internal error: %1\n\nThis is a bug in Sinew; please "
                               "report it. Save your work under a new name.")
                    .arg(what));
        });
    }
};

struct Options {
    QCommandLineOption set{QStringLiteral("set"),
                           QStringLiteral("Set a DOF position after opening (radians, or degrees with "
                                          "deg: link1rz=20deg); may be repeated."),
                           QStringLiteral("DOF=VALUE")};
    QCommandLineOption equilibrate{QStringLiteral("equilibrate"),
                                   QStringLiteral("Equilibrate after opening (Tools -> Equilibrate).")};
    QCommandLineOption preferences{QStringLiteral("preferences"),
                                   QStringLiteral("Preferences file (default: $SINEW_PREFERENCES, else "
                                                  "~/.config/sinew/preferences.json)."),
                                   QStringLiteral("FILE")};
    QCommandLineOption screenshot{QStringLiteral("screenshot"),
                                  QStringLiteral("Write a PNG of the whole main window once the view is "
                                                 "drawn, then quit."),
                                  QStringLiteral("PNG")};
    QCommandLineOption size{QStringLiteral("window-size"), QStringLiteral("Main window size, e.g. 1400x900."),
                            QStringLiteral("WxH")};
};

void describe(QCommandLineParser& parser, const Options& o) {
    parser.setApplicationDescription(QStringLiteral(
        "Sinew: a neuromechanical simulator. Opens a Neuromechanic body file (.nmcb or .nmco) "
        "in a model tree and a 3-D view; simulate (F5), equilibrate (F6), analyse stability."));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(QStringLiteral("FILE"), QStringLiteral("body file to open (.nmcb or .nmco)"),
                                 QStringLiteral("[FILE]"));
    parser.addOptions({o.set, o.equilibrate, o.preferences, o.screenshot, o.size});
}

void setIdentity() {
    QCoreApplication::setOrganizationName(QStringLiteral("Sinew"));
    QCoreApplication::setApplicationName(QStringLiteral("sinew-gui"));
    QCoreApplication::setApplicationVersion(QString::fromLatin1(sinew::kVersion));
}

}  // namespace

int main(int argc, char** argv) {
    const Options o;
    // --help and --version need no display: answer them before a window system is opened.
    for (int i = 1; i < argc; ++i) {
        const QByteArray a(argv[i]);
        if (a == "-h" || a == "--help" || a == "-?" || a == "--help-all" || a == "-v" || a == "--version") {
            QCoreApplication core(argc, argv);
            setIdentity();
            QCommandLineParser parser;
            describe(parser, o);
            parser.process(core);  // prints and exits
            return 0;
        }
    }
    GuardedApplication app(argc, argv);
    setIdentity();
    QCommandLineParser parser;
    describe(parser, o);
    parser.process(app);
    const QCommandLineOption &set = o.set, &equilibrate = o.equilibrate, &preferences = o.preferences,
                             &screenshot = o.screenshot, &size = o.size;

    const QStringList files = parser.positionalArguments();
    if (files.size() > 1) {
        std::fprintf(stderr, "sinew-gui: at most one FILE (got %lld)\n", static_cast<long long>(files.size()));
        return 2;
    }
    if ((parser.isSet(set) || parser.isSet(equilibrate)) && files.isEmpty()) {
        std::fprintf(stderr, "sinew-gui: --set and --equilibrate need a FILE\n");
        return 2;
    }

    sinew::gui::MainWindowOptions options;
    options.preferencesPath = parser.value(preferences);
    options.restoreWindowState = !parser.isSet(screenshot);
    if (parser.isSet(screenshot))
        options.prompts = std::make_shared<sinew::gui::ConsolePrompts>();  // no one to ask
    sinew::gui::MainWindow window(options);
    if (parser.isSet(size)) {
        const QStringList wh = parser.value(size).split('x');
        bool okW = false, okH = false;
        const int w = wh.value(0).toInt(&okW), h = wh.value(1).toInt(&okH);
        if (wh.size() != 2 || !okW || !okH || w <= 0 || h <= 0) {
            std::fprintf(stderr, "sinew-gui: --window-size expects WxH, e.g. 1400x900\n");
            return 2;
        }
        window.resize(w, h);
    }
    window.show();

    int status = 0;
    if (!files.isEmpty()) {
        if (!window.openFile(files.first())) status = 1;
        for (const QString& s : parser.values(set)) {
            QString error;
            if (status == 0 && !window.applyDofSetting(s, &error)) {
                std::fprintf(stderr, "sinew-gui: --set %s: %s\n", qPrintable(s), qPrintable(error));
                status = 1;
            }
        }
        if (status == 0 && parser.isSet(equilibrate) && !window.equilibrate()) status = 1;
    }

    if (parser.isSet(screenshot)) {
        const QString out = parser.value(screenshot);
        auto grab = [&window, out] {
            const bool ok = window.grab().save(out, "PNG");
            if (!ok) std::fprintf(stderr, "sinew-gui: cannot write %s\n", qPrintable(out));
            QApplication::exit(ok ? 0 : 1);
        };
        // Wait for the view's full-quality frame (a few seconds at most) so the picture is complete.
        auto* viewport = window.viewport();
        if (status != 0 || viewport->isSettled()) {
            QTimer::singleShot(0, &window, grab);
        } else {
            QObject::connect(viewport, &sinew::gui::ViewportWidget::settled, &window,
                             [grab] { QTimer::singleShot(100, grab); }, Qt::SingleShotConnection);
            QTimer::singleShot(30000, &window, grab);
        }
        const int rc = QApplication::exec();
        return status != 0 ? status : rc;
    }
    return QApplication::exec();
}
