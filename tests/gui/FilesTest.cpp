// Files: open (broken files leave the current model), save (atomic, edits kept), unsaved
// changes never lost silently, recent files, and the command line.
#include <QAction>
#include <QDoubleSpinBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QRegularExpression>
#include <QProcess>
#include <QDesktopServices>
#include <QMenu>
#include <QComboBox>
#include <QLineEdit>
#include <QUrl>
#include <QSortFilterProxyModel>
#include <QTemporaryDir>
#include <QTest>

#include "GuiTestSupport.h"
#include "JointEditor.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "ModelTreeDock.h"
#include "ModelTreeModel.h"
#include "session/SimulationController.h"
#include "sinew/model/Compiler.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

// The ten-muscle model with one line changed.
QString writeVariant(const QTemporaryDir& dir, const QString& name, const QString& from, const QString& to) {
    QFile in(modelPath());
    if (!in.open(QIODevice::ReadOnly)) return {};
    QString text = QString::fromUtf8(in.readAll());
    text.replace(from, to);
    const QString path = dir.filePath(name);
    QFile out(path);
    if (!out.open(QIODevice::WriteOnly)) return {};
    out.write(text.toUtf8());
    return path;
}

}  // namespace

// Receives the URLs QDesktopServices would open.
class UrlCatcher : public QObject {
    Q_OBJECT
public:
    QList<QUrl> urls;
public slots:
    void open(const QUrl& url) { urls << url; }
};

class FilesTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void brokenFileKeepsCurrentModel() {
        TestWindow w = openWindow();
        QTemporaryDir dir;
        const QString broken = writeVariant(dir, "broken.nmcb", "<MaxForce>80</MaxForce>", "<MaxForce>eighty</MaxForce>");
        QVERIFY(!broken.isEmpty());
        QVERIFY(w->applyDofSetting("link1rz=10deg"));  // unsaved work in the open model
        const QString title = w->windowTitle();
        w->log()->clear();
        QVERIFY(!w->openFile(broken));
        const QString log = w->log()->text();
        QVERIFY2(log.contains(QRegularExpression("broken\\.nmcb:\\d+: error: .*MaxForce.*'eighty' is not a finite number")),
                 qPrintable(log));
        QVERIFY(log.contains("stays open"));
        QCOMPARE(w.prompts->saveQuestions, 0);  // nothing was replaced, so nothing to ask
        QCOMPARE(w->session()->filePath(), modelPath());
        QVERIFY(w->session()->isModified());
        QCOMPARE(w->windowTitle(), title);
        QCOMPARE(w->session()->model()->muscles.size(), std::size_t(10));
        // Malformed XML too.
        QFile junk(dir.filePath("junk.nmcb"));
        QVERIFY(junk.open(QIODevice::WriteOnly));
        junk.write("<NeuromechanicFile><Bodies></NeuromechanicFile>");
        junk.close();
        QVERIFY(!w->openFile(junk.fileName()));
        QVERIFY(w->log()->text().contains("malformed XML"));
        QCOMPARE(w->session()->filePath(), modelPath());
        // Said to the user, in words and with the line, not only in the log.
        QCOMPARE(w.prompts->errors.size(), 2);
        QVERIFY2(w.prompts->errors[0].contains("'eighty' is not a finite number"),
                 qPrintable(w.prompts->errors[0]));
        QVERIFY(w.prompts->errors[0].contains("stays open"));
        const QString xml = w.prompts->errors[1];
        QVERIFY2(xml.contains(QRegularExpression(
                     "junk\\.nmcb:1: error: malformed XML: an end tag does not match "
                     "the open element <Bodies>")),
                 qPrintable(xml));
        QVERIFY(!xml.contains("XML_ERROR"));
    }

    void recentFileThatFailsLeavesTheListAndNamesShowFolders() {
        QTemporaryDir dir;
        const QString other = writeVariant(dir, "three_link_pendulum_muscles.nmcb",
                                           "<MaxForce>80</MaxForce>", "<MaxForce>70</MaxForce>");
        TestWindow w = openWindow();
        QVERIFY(w->openFile(other));
        QVERIFY(w->openFile(modelPath()));
        QCOMPARE(w->recentFiles().size(), 2);
        // Two files of one name: the menu tells them apart by their folders.
        auto* recent = w->findChild<QMenu*>();
        QStringList texts;
        for (QMenu* m : w->findChildren<QMenu*>())
            if (m->title().contains("Recent"))
                for (QAction* a : m->actions()) texts << a->text();
        QVERIFY2(texts.size() >= 2 && texts[0] != texts[1], qPrintable(texts.join(" | ")));
        QVERIFY(texts[0].contains(QFileInfo(modelPath()).absoluteDir().dirName()));
        QVERIFY(texts[1].contains(QFileInfo(other).absoluteDir().dirName()));
        Q_UNUSED(recent);
        // The other one breaks; opening it from the menu says why and takes it off the list.
        QFile f(other);
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write("not xml at all <");
        f.close();
        for (QMenu* m : w->findChildren<QMenu*>())
            if (m->title().contains("Recent")) m->actions().value(1)->trigger();
        QCOMPARE(w.prompts->errors.size(), 1);
        QVERIFY(w.prompts->errors[0].contains("removed from File → Open Recent"));
        QCOMPARE(w->recentFiles(), QStringList{QFileInfo(modelPath()).absoluteFilePath()});
    }

    void anotherFileStartsClean() {
        TestWindow w = openWindow();
        w->modelTree()->searchBox()->setText("Mass");
        w->jointEditor()->postureBox()->setCurrentText("bent");
        QVERIFY(w->openFile(modelPath("three_link_pendulum.nmcb")));
        QCOMPARE(w->modelTree()->searchBox()->text(), QString());
        QCOMPARE(w->jointEditor()->postureBox()->currentText(), QString());
        QVERIFY(w->modelTree()->proxyModel()->rowCount() > 0);
    }

    void guideAndDialogsBesideTheView() {
        TestWindow w = openWindow();
        // Help -> Sinew Guide opens docs/gui.md with the desktop's program (F1).
        const QUrl url = MainWindow::guideUrl("gui.md");
        QVERIFY(url.isLocalFile());
        QVERIFY(QFileInfo::exists(url.toLocalFile()));
        UrlCatcher catcher;
        QDesktopServices::setUrlHandler("file", &catcher, "open");
        QVERIFY(w->action("Guide"));
        QCOMPARE(w->action("Guide")->shortcut(), QKeySequence(QKeySequence::HelpContents));
        w->action("Guide")->trigger();
        QDesktopServices::unsetUrlHandler("file");
        QCOMPARE(catcher.urls, QList<QUrl>{url});
        QVERIFY(w.prompts->errors.isEmpty());
        // A live dialog goes beside the view, not over it.
        const QRect screen(0, 0, 1920, 1080), view(330, 100, 600, 500);
        const QSize dialog(500, 600);
        const QRect right(MainWindow::placeBeside(view, dialog, screen), dialog);
        QVERIFY(!right.intersects(view) && screen.contains(right));
        QVERIFY(right.left() > view.right());
        const QRect left(MainWindow::placeBeside(QRect(1000, 100, 800, 500), dialog, screen),
                         dialog);
        QVERIFY(!left.intersects(QRect(1000, 100, 800, 500)) && screen.contains(left));
        const QRect below(MainWindow::placeBeside(QRect(100, 50, 1700, 400), dialog, screen),
                          dialog);
        QVERIFY(screen.contains(below));
        QVERIFY(below.top() > 400);
    }

    void unsavedChangesAreAskedAbout() {
        TestWindow w = openWindow();
        QTemporaryDir dir;
        const QString copy = dir.filePath("copy.nmcb");
        QVERIFY(w->saveAs(copy));
        QVERIFY(w->applyDofSetting("link1rz=10deg"));
        QVERIFY(w->session()->isModified());
        QVERIFY(w->windowTitle().contains("copy.nmcb"));
        // Cancel: nothing happens.
        w.prompts->answer = UserPrompts::SaveChoice::Cancel;
        QVERIFY(!w->openFile(modelPath("three_link_pendulum.nmcb")));
        QCOMPARE(w.prompts->saveQuestions, 1);
        QCOMPARE(w->session()->filePath(), copy);
        QVERIFY(!w->closeModel());
        QVERIFY(w->session()->hasModel());
        QVERIFY(!w->close());  // the window stays too
        QVERIFY(w->isVisible());
        // Save: written, then the other file opens.
        w.prompts->answer = UserPrompts::SaveChoice::Save;
        QVERIFY(w->openFile(modelPath("three_link_pendulum.nmcb")));
        QCOMPARE(w->session()->filePath(), modelPath("three_link_pendulum.nmcb"));
        auto saved = sinew::model::loadModel(copy.toStdString());
        QVERIFY(saved.compiled.ok());
        const auto& m = *saved.compiled.model;
        QCOMPARE(m.dof(*m.findDof("link1rz")).position, 10 * 3.14159265358979323846 / 180);
        // Discard: the edit is dropped without a save.
        QVERIFY(w->applyDofSetting("link1rz=0.5"));
        w.prompts->answer = UserPrompts::SaveChoice::Discard;
        const int asked = w.prompts->saveQuestions;
        QVERIFY(w->closeModel());
        QCOMPARE(w.prompts->saveQuestions, asked + 1);
        QVERIFY(!w->session()->hasModel());
        QVERIFY(!w->action("Save")->isEnabled());
        // No changes: no question.
        QVERIFY(w->openFile(copy));
        QVERIFY(w->closeModel());
        QCOMPARE(w.prompts->saveQuestions, asked + 1);
    }

    void saveKeepsEditsAndIsAtomic() {
        TestWindow w = openWindow();
        QTemporaryDir dir;
        const QString path = dir.filePath("model.nmcb");
        QVERIFY(w->saveAs(path));
        QVERIFY(w->applyDofSetting("link3rz=-15deg"));
        QVERIFY(w->equilibrate());
        QVERIFY(w->windowTitle().contains("[*]") || w->isWindowModified());
        QVERIFY(w->isWindowModified());
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        QTest::keyClick(w.window.get(), Qt::Key_S, Qt::ControlModifier);  // Ctrl+S
        QVERIFY(!w->session()->isModified());
        QVERIFY(!w->isWindowModified());
        // No temporary files left beside it; the file compiles to what the window shows.
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files), QStringList{"model.nmcb"});
        auto loaded = sinew::model::loadModel(path.toStdString());
        QVERIFY(loaded.compiled.ok());
        const auto& saved = *loaded.compiled.model;
        const auto& shown = *w->session()->model();
        QCOMPARE(saved.dof(*saved.findDof("link3rz")).position, shown.dof(*shown.findDof("link3rz")).position);
        for (std::size_t i = 0; i < saved.neurons.size(); ++i) QCOMPARE(saved.neurons[i].synapse, shown.neurons[i].synapse);
        // Saving into a folder that does not exist fails and says so; the model stays modified.
        QVERIFY(w->applyDofSetting("link3rz=0"));
        QVERIFY(!w->saveAs(dir.filePath("missing/model.nmcb")));
        QVERIFY(w->session()->isModified());
        QCOMPARE(w.prompts->errors.size(), 1);
    }

    void simulationResultsExportAndReopen() {
        TestWindow w = openWindow();
        QVERIFY(!w->action("ExportResults")->isEnabled());
        QVERIFY(w->applyDofSetting("link1rz=15deg"));
        w->action("RealTime")->setChecked(false);
        w->durationBox()->setValue(0.2);
        w->action("Run")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(w->simulation()->state(), SimulationController::State::Finished, 60000);
        QVERIFY(w->action("ExportResults")->isEnabled());
        QTemporaryDir dir;
        QVERIFY(w->exportResults(dir.filePath("run.nmco")));
        QVERIFY(w->exportResults(dir.filePath("run.csv")));
        QFile csv(dir.filePath("run.csv"));
        QVERIFY(csv.open(QIODevice::ReadOnly));
        QCOMPARE(csv.readAll().count('\n'), 1 + 21);  // header + 21 samples
        // An output file opens like a body file (its <Dynamic> samples are kept, not used).
        w.prompts->answer = UserPrompts::SaveChoice::Discard;
        QVERIFY(w->openFile(dir.filePath("run.nmco")));
        QCOMPARE(w->session()->model()->muscles.size(), std::size_t(10));
        QVERIFY(w->modelTree()->treeModel()->indexForPath("NeuromechanicFile/Dynamic").isValid());
        const auto& m = *w->session()->model();
        QCOMPARE(m.dof(*m.findDof("link1rz")).position, 15 * 3.14159265358979323846 / 180);
    }

    void recentFilesRemembered() {
        {
            TestWindow w = openWindow();
            QVERIFY(w->openFile(modelPath("pendulum.nmcb")));
            QCOMPARE(w->recentFiles().value(0), QFileInfo(modelPath("pendulum.nmcb")).absoluteFilePath());
            QCOMPARE(w->recentFiles().value(1), QFileInfo(modelPath()).absoluteFilePath());
        }
        TestWindow again = openWindow(QString());
        QVERIFY(!again->session()->hasModel());
        QCOMPARE(again->recentFiles().value(0), QFileInfo(modelPath("pendulum.nmcb")).absoluteFilePath());
    }

    void commandLineHelp() {
        QProcess gui;
        gui.start(SINEW_GUI, {"--help"});
        QVERIFY(gui.waitForFinished(30000));
        QCOMPARE(gui.exitCode(), 0);
        const QString help = QString::fromUtf8(gui.readAllStandardOutput());
        for (const char* s : {"FILE", "--screenshot", "--set", "--equilibrate", "--preferences"})
            QVERIFY2(help.contains(QString::fromLatin1(s)), qPrintable(help));
        // A window with a file, screenshot and quit (what docs/main-window.png is made with).
        QTemporaryDir dir;
        QProcess shot;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("QT_QPA_PLATFORM", "offscreen");
        shot.setProcessEnvironment(env);
        shot.start(SINEW_GUI, {modelPath(), "--set", "link1rz=20deg", "--equilibrate", "--window-size", "800x600",
                               "--screenshot", dir.filePath("window.png")});
        QVERIFY(shot.waitForFinished(120000));
        QVERIFY2(shot.exitCode() == 0, shot.readAllStandardError().constData());
        QCOMPARE(QImage(dir.filePath("window.png")).size(), QSize(800, 600));
        // A bad DOF is an error with a reason.
        QProcess bad;
        bad.setProcessEnvironment(env);
        bad.start(SINEW_GUI, {modelPath(), "--set", "nosuchdof=1", "--screenshot", dir.filePath("bad.png")});
        QVERIFY(bad.waitForFinished(60000));
        QCOMPARE(bad.exitCode(), 1);
        QVERIFY(QString::fromUtf8(bad.readAllStandardError()).contains("nosuchdof"));
    }
};

QTEST_MAIN(FilesTest)
#include "FilesTest.moc"
