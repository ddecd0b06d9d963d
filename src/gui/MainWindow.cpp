#include "MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QCheckBox>
#include <QComboBox>
#include <QDesktopServices>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QScreen>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QTableWidget>
#include <QLineEdit>
#include <QTimer>
#include <QToolBar>
#include <QUndoView>
#include <QUrl>
#include <cmath>
#include <optional>

#include "AtlasDock.h"
#include "EquilibrationEditor.h"
#include "FrameRenderer.h"
#include "InspectorDock.h"
#include "JointEditor.h"
#include "LiveEquilibrator.h"
#include "LogDock.h"
#include "ModeDock.h"
#include "ModelBuilder.h"
#include "PlotDock.h"
#include "session/ModelSession.h"
#include "ModelTreeDock.h"
#include "PreferencesDialog.h"
#include "PreferencesStore.h"
#include "ProgressRun.h"
#include "ScreenshotDialog.h"
#include "session/SimulationController.h"
#include "UserPrompts.h"
#include "ViewportWidget.h"
#include "WindowShortcuts.h"
#include "sinew/analysis/ActivationPatterns.h"
#include "sinew/analysis/EquilibrationReport.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/PatternReport.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Recording.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/model/DocumentEdits.h"
#include "sinew/model/DofSetting.h"
#include "sinew/render/Png.h"

namespace sinew::gui {

namespace {

constexpr int kMaxRecentFiles = 8;
const char* const kRecentKey = "recentFiles";

// Runs `work` with a wait cursor and a status-bar message.
template <class F>
auto busy(QStatusBar* bar, const QString& message, F&& work) {
    bar->showMessage(message);
    QApplication::setOverrideCursor(Qt::WaitCursor);
    QApplication::processEvents(QEventLoop::ExcludeUserInputEvents);
    struct Restore {
        ~Restore() { QApplication::restoreOverrideCursor(); }
    } restore;
    return work();
}

// The analysis behind F6 and Shift+F6, with the mode shapes the Modes dock animates.
analysis::StabilityOptions withModeShapes() {
    analysis::StabilityOptions options;
    options.modeShapes = true;
    return options;
}

}  // namespace

MainWindow::MainWindow(MainWindowOptions options, QWidget* parent)
    : QMainWindow(parent),
      session_(new ModelSession(this)),
      prefs_(new PreferencesStore(options.preferencesPath, this)),
      controller_(new SimulationController(session_, this)),
      prompts_(options.prompts ? options.prompts : std::make_shared<MessageBoxPrompts>()) {
    setObjectName(QStringLiteral("MainWindow"));
    viewport_ = new ViewportWidget(session_, prefs_, this);
    viewport_->setPushController(controller_);  // Ctrl+drag on a body during a run
    setCentralWidget(viewport_);
    createDocks();
    builder_ = new ModelBuilder(session_, tree_, viewport_, this);
    createActions();
    createMenus();
    createToolBar();
    new WindowShortcuts(this);  // the actions' shortcuts work wherever the focus is
    progress_ = new QProgressBar(this);
    progress_->setRange(0, 1000);
    progress_->setMaximumWidth(180);
    progress_->setTextVisible(false);
    progress_->hide();
    statusBar()->addPermanentWidget(progress_);

    connect(session_, &ModelSession::logMessage, log_, &LogDock::append);
    connect(controller_, &SimulationController::logMessage, log_, &LogDock::append);
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        updateActions();
        updateTitle();
        updateTime();
    });
    connect(session_, &ModelSession::filePathChanged, this, &MainWindow::updateTitle);
    connect(session_, &ModelSession::modifiedChanged, this, &MainWindow::updateTitle);
    connect(session_, &ModelSession::documentChanged, this, &MainWindow::updateTime);
    connect(session_, &ModelSession::editRefused, this, [this](const QString& label, const QString& why) {
        statusBar()->showMessage(tr("%1 refused: %2").arg(label, why.section('\n', 0, 0)), 8000);
        prompts_->showError(this, tr("Edit Refused"),
                            tr("%1 was refused; the old value is kept.\n\n%2").arg(label, why));
    });
    connect(controller_, &SimulationController::timeChanged, this, [this] {
        updateTime();
        showSimulationStatus(false);
    });
    connect(controller_, &SimulationController::samplesChanged, this, &MainWindow::updateActions);
    connect(controller_, &SimulationController::sampleShown, this, &MainWindow::updateTimeline);
    connect(controller_, &SimulationController::stateChanged, this, [this] {
        updateActions();
        progress_->setVisible(controller_->isRunning());
        showSimulationStatus(true);
    });
    connect(controller_, &SimulationController::runStoppedByEdit, this,
            [this](double at, int samples) {
                statusBar()->showMessage(
                    tr("The edit stopped the run at t = %1 s (its %2 samples stay on the "
                       "timeline); showing the file's state, t = %3 s")
                        .arg(at, 0, 'f', 3)
                        .arg(samples)
                        .arg(controller_->time(), 0, 'f', 3),
                    10000);
            });
    connect(controller_, &SimulationController::progress, this,
            [this](double f) { progress_->setValue(static_cast<int>(std::lround(f * 1000))); });
    connect(tree_, &ModelTreeDock::objectSelected, viewport_, &ViewportWidget::setHighlight);
    connect(tree_, &ModelTreeDock::objectSelected, inspector_, &InspectorDock::setObject);
    connect(viewport_, &ViewportWidget::objectPicked, tree_, &ModelTreeDock::selectObject);
    connect(log_, &LogDock::elementPathActivated, this, [this](const QString& path) {
        tree_->show();
        tree_->selectPath(path);
    });
    connect(equilibration_, &EquilibrationEditor::equilibrateRequested, this, &MainWindow::equilibrate);
    // Equilibrate while dragging (LiveEquilibrator.h): the joint editor's posture edits.
    live_ = new LiveEquilibrator(session_, this);
    connect(joints_, &JointEditor::postureEdited, live_, &LiveEquilibrator::request);
    connect(joints_->liveEquilibrationBox(), &QCheckBox::toggled, this, [this](bool on) {
        live_->setEnabled(on);
        prefs_->setEquilibrateWhileDragging(on);
    });
    joints_->liveEquilibrationBox()->setChecked(prefs_->equilibrateWhileDragging());
    connect(live_, &LiveEquilibrator::resultApplied, this, [this](const QString& line) {
        statusBar()->showMessage(line, 10000);
        viewport_->releaseFrames();  // the equilibrium's frame, not the posture's before it
    });
    connect(live_, &LiveEquilibrator::stabilityAnalysed, plots_, &PlotDock::setStability);
    connect(joints_, &JointEditor::sliderDragged, viewport_, [this] {
        viewport_->noteInteraction();
        if (live_->isEnabled()) viewport_->holdFrames(50);
    });
    connect(atlas_, &AtlasDock::postureChosen, this, &MainWindow::equilibrateAtPosture);
    // Zero All puts the model upright again: show all of it (after the edit, which redraws).
    connect(joints_->zeroAllButton(), &QPushButton::clicked, viewport_, &ViewportWidget::frameAll);

    if (!prefs_->loadMessage().isEmpty())
        log_->append(tr("warning: %1: %2").arg(prefs_->path(), prefs_->loadMessage()));

    resize(1400, 900);
    resetLayout();
    if (options.restoreWindowState) {
        QSettings settings;
        restoreGeometry(settings.value(QStringLiteral("geometry")).toByteArray());
        restoreState(settings.value(QStringLiteral("windowState")).toByteArray());
    }
    updateActions();
    updateTitle();
    updateTime();
    updateRecentMenu();
    statusBar()->showMessage(tr("Ready"));
}

MainWindow::~MainWindow() {
    controller_->stop();
    live_->setEnabled(false);  // joins its worker while the session is still there
    // The session and the controller are children, destroyed after this body: nothing they
    // send on their way out may reach this half-destroyed window.
    disconnect(session_, nullptr, this, nullptr);
    disconnect(controller_, nullptr, this, nullptr);
}

void MainWindow::setPrompts(std::shared_ptr<UserPrompts> prompts) {
    prompts_ = prompts ? std::move(prompts) : std::make_shared<MessageBoxPrompts>();
}

QAction* MainWindow::action(const QString& name) const {
    return findChild<QAction*>(name, Qt::FindDirectChildrenOnly);
}

QAction* MainWindow::addAction(QMenu* menu, const QString& name, const QString& text,
                               const QKeySequence& shortcut) {
    auto* a = new QAction(text, this);
    a->setObjectName(name);
    if (!shortcut.isEmpty()) a->setShortcut(shortcut);
    if (menu) menu->addAction(a);
    return a;
}

// ---------------------------------------------------------------------------------------
// Building the window

void MainWindow::createDocks() {
    tree_ = new ModelTreeDock(session_, this);
    inspector_ = new InspectorDock(session_, this);
    joints_ = new JointEditor(session_, this);
    equilibration_ = new EquilibrationEditor(session_, this);
    log_ = new LogDock(this);
    plots_ = new PlotDock(session_, controller_, this);
    modes_ = new ModeDock(session_, controller_, viewport_, this);
    atlas_ = new AtlasDock(session_, this);
    history_ = new QDockWidget(tr("History"), this);
    history_->setObjectName(QStringLiteral("HistoryDock"));
    auto* undoView = new QUndoView(session_->undoStack(), history_);
    undoView->setEmptyLabel(tr("<opened>"));
    history_->setWidget(undoView);
}

void MainWindow::resetLayout() {
    // The tree above the inspector (the history a tab beside the tree) on the left, the
    // joints above the equilibration editor on the right, the log and the plots as tabs
    // below, the two toolbars at the top; the docks at their default sizes.
    for (QDockWidget* d : docks()) {
        d->setFloating(false);
        removeDockWidget(d);
    }
    const std::pair<QDockWidget*, Qt::DockWidgetArea> areas[] = {
        {tree_, Qt::LeftDockWidgetArea},           {inspector_, Qt::LeftDockWidgetArea},
        {history_, Qt::LeftDockWidgetArea},        {joints_, Qt::RightDockWidgetArea},
        {equilibration_, Qt::RightDockWidgetArea}, {log_, Qt::BottomDockWidgetArea},
        {plots_, Qt::BottomDockWidgetArea},        {modes_, Qt::BottomDockWidgetArea},
        {atlas_, Qt::BottomDockWidgetArea}};
    for (const auto& [dock, area] : areas) addDockWidget(area, dock);
    splitDockWidget(tree_, inspector_, Qt::Vertical);
    tabifyDockWidget(tree_, history_);
    splitDockWidget(joints_, equilibration_, Qt::Vertical);
    tabifyDockWidget(log_, plots_);
    tabifyDockWidget(plots_, modes_);
    tabifyDockWidget(plots_, atlas_);
    for (QDockWidget* d : docks()) d->setVisible(d != history_ && d != atlas_);
    tree_->raise();
    log_->raise();
    for (QToolBar* bar : {simulationBar_, timelineBar_}) removeToolBar(bar);
    addToolBar(Qt::TopToolBarArea, simulationBar_);
    addToolBarBreak(Qt::TopToolBarArea);
    addToolBar(Qt::TopToolBarArea, timelineBar_);
    for (QToolBar* bar : {simulationBar_, timelineBar_}) bar->show();
    preferred_ = DockSizes{};
    resizeDocks({tree_, inspector_}, {480, 270}, Qt::Vertical);
    resizeDocks({joints_, equilibration_}, {205, 365}, Qt::Vertical);
    applyLayoutPolicy();
}

QList<QDockWidget*> MainWindow::docks() const {
    return {tree_, inspector_, history_, joints_, equilibration_, log_, plots_, modes_, atlas_};
}

QDockWidget* MainWindow::dockIn(Qt::DockWidgetArea area) const {
    for (QDockWidget* d : docks())
        if (d->isVisible() && !d->isFloating() && dockWidgetArea(d) == area) return d;
    return nullptr;
}

void MainWindow::applyLayoutPolicy() {
    // The 3-D view keeps at least 40% of the width and 45% of the height between the
    // toolbars and the status bar: the docks give way (down to their minimum sizes), and
    // come back to their preferred sizes when there is room again.
    layoutPending_ = false;
    QDockWidget* left = dockIn(Qt::LeftDockWidgetArea);
    QDockWidget* right = dockIn(Qt::RightDockWidgetArea);
    QDockWidget* bottom = dockIn(Qt::BottomDockWidgetArea);
    double l = left ? preferred_.left : 0, r = right ? preferred_.right : 0;
    const double sides = 0.6 * width() - 16;  // (the separators take a few pixels)
    if (l + r > sides) {
        const double k = sides / (l + r);
        l *= k, r *= k;
        // A side held at its minimum leaves the other less.
        const double lMin = left ? left->minimumSizeHint().width() : 0;
        const double rMin = right ? right->minimumSizeHint().width() : 0;
        if (r < rMin) r = rMin, l = std::max(lMin, sides - r);
        if (l < lMin) l = lMin, r = std::max(rMin, sides - l);
    }
    QList<QDockWidget*> across;
    QList<int> widths;
    if (left) across << left, widths << static_cast<int>(l);
    if (right) across << right, widths << static_cast<int>(r);
    applying_ = true;
    if (!across.isEmpty()) resizeDocks(across, widths, Qt::Horizontal);
    if (bottom) {
        const int room = centralWidget()->height() + bottom->height();
        resizeDocks({bottom}, {static_cast<int>(std::min<double>(preferred_.bottom, 0.55 * room))},
                    Qt::Vertical);
    }
    applying_ = false;
    QTimer::singleShot(0, this, [this] { applied_ = currentDockSizes(); });  // once laid out
    // Narrow windows: icons only, so the toolbar fits.
    simulationBar_->setToolButtonStyle(width() < 1180 ? Qt::ToolButtonIconOnly
                                                      : Qt::ToolButtonTextBesideIcon);
}

MainWindow::DockSizes MainWindow::currentDockSizes() const {
    DockSizes s = preferred_;
    if (QDockWidget* d = dockIn(Qt::LeftDockWidgetArea)) s.left = d->width();
    if (QDockWidget* d = dockIn(Qt::RightDockWidgetArea)) s.right = d->width();
    if (QDockWidget* d = dockIn(Qt::BottomDockWidgetArea)) s.bottom = d->height();
    return s;
}

void MainWindow::resizeEvent(QResizeEvent* event) {
    QMainWindow::resizeEvent(event);
    if (layoutPending_) return;
    layoutPending_ = true;  // after the main window's own layout has placed the docks
    QTimer::singleShot(0, this, &MainWindow::applyLayoutPolicy);
}

bool MainWindow::event(QEvent* event) {
    const bool handled = QMainWindow::event(event);
    // A separator dragged by the user (the main window's own mouse events): what they
    // made is what they prefer.
    if (event->type() == QEvent::MouseButtonRelease && !applying_) {
        const DockSizes now = currentDockSizes();
        if (now.left != applied_.left || now.right != applied_.right ||
            now.bottom != applied_.bottom) {
            preferred_ = now;
            applied_ = now;
        }
    }
    return handled;
}

void MainWindow::createActions() {
    // Created here, placed in menus and the toolbar below; object names are the lookup keys.
    QAction* undo = session_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setObjectName(QStringLiteral("Undo"));
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = session_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setObjectName(QStringLiteral("Redo"));
    redo->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
}

void MainWindow::createMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    connect(addAction(file, QStringLiteral("Open"), tr("&Open…"), QKeySequence::Open),
            &QAction::triggered, this, &MainWindow::openDialog);
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    file->addSeparator();
    QAction* save = addAction(file, QStringLiteral("Save"), tr("&Save"), QKeySequence::Save);
    connect(save, &QAction::triggered, this, &MainWindow::save);
    QAction* saveAs = addAction(file, QStringLiteral("SaveAs"), tr("Save &As…"),
                                QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    connect(saveAs, &QAction::triggered, this, &MainWindow::saveAsDialog);
    QAction* close = addAction(file, QStringLiteral("Close"), tr("&Close"), QKeySequence::Close);
    connect(close, &QAction::triggered, this, &MainWindow::closeModel);
    file->addSeparator();
    QAction* shot = addAction(file, QStringLiteral("ExportScreenshot"), tr("Export Scree&nshot…"),
                              QKeySequence(Qt::CTRL | Qt::Key_E));
    connect(shot, &QAction::triggered, this, &MainWindow::exportScreenshotDialog);
    QAction* results = addAction(file, QStringLiteral("ExportResults"), tr("Export Simulation &Results…"));
    connect(results, &QAction::triggered, this, &MainWindow::exportResultsDialog);
    file->addSeparator();
    connect(addAction(file, QStringLiteral("Preferences"), tr("&Preferences…"),
                      QKeySequence(Qt::CTRL | Qt::Key_Comma)),
            &QAction::triggered, this, &MainWindow::showPreferences);
    file->addSeparator();
    QAction* quit = addAction(file, QStringLiteral("Quit"), tr("&Quit"), QKeySequence::Quit);
    connect(quit, &QAction::triggered, this, &QWidget::close);
    modelActions_ << save << saveAs << close << shot;

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    edit->addAction(action(QStringLiteral("Undo")));
    edit->addAction(action(QStringLiteral("Redo")));
    edit->addSeparator();
    // Each shows its dock (View holds the toggles) and puts the keyboard focus in it.
    QAction* dofs = addAction(edit, QStringLiteral("DegreesOfFreedom"), tr("&Degrees of Freedom"),
                              QKeySequence(Qt::CTRL | Qt::Key_D));
    connect(dofs, &QAction::triggered, this, [this] {
        joints_->show();
        joints_->raise();
        joints_->focusFirstDof();
    });
    QAction* eq =
        addAction(edit, QStringLiteral("EquilibrationEditor"), tr("&Equilibration Editor"));
    connect(eq, &QAction::triggered, this, [this] {
        equilibration_->show();
        equilibration_->raise();
        equilibration_->table()->setFocus(Qt::ShortcutFocusReason);
    });
    edit->addAction(builder_->deleteAction());
    edit->addSeparator();
    QAction* find = addAction(edit, QStringLiteral("FindInTree"), tr("&Find in Model Tree"),
                              QKeySequence::Find);
    connect(find, &QAction::triggered, this, [this] {
        tree_->show();
        tree_->raise();
        tree_->searchBox()->setFocus(Qt::ShortcutFocusReason);
        tree_->searchBox()->selectAll();
    });

    QMenu* add = menuBar()->addMenu(tr("&Add"));
    add->setObjectName(QStringLiteral("AddMenu"));
    for (QAction* a : builder_->addActions()) add->addAction(a);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    const std::pair<const char*, QString> views[] = {
        {"default", tr("&Default View")}, {"front", tr("&Front")}, {"side", tr("&Side")}, {"top", tr("&Top")}};
    int key = 0;
    for (const auto& [name, text] : views) {
        const QString n = QString::fromLatin1(name);
        QAction* a = addAction(view, QStringLiteral("View_") + n, text,
                               QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_1 + key++)));
        connect(a, &QAction::triggered, this, [this, n] { viewport_->setNamedView(n); });
        modelActions_ << a;
    }
    QAction* frame = addAction(view, QStringLiteral("FrameAll"), tr("Frame &All"),
                               QKeySequence(Qt::CTRL | Qt::Key_0));
    frame->setIcon(style()->standardIcon(QStyle::SP_TitleBarMaxButton));
    frame->setToolTip(
        tr("Frame the whole model from the current direction (Ctrl+0, or F in the view)"));
    connect(frame, &QAction::triggered, viewport_, &ViewportWidget::frameAll);
    modelActions_ << frame;
    view->addSeparator();
    for (QDockWidget* d : docks()) view->addAction(d->toggleViewAction());
    view->addSeparator();
    connect(addAction(view, QStringLiteral("ResetLayout"), tr("&Reset Layout")),
            &QAction::triggered, this, &MainWindow::resetLayout);

    QMenu* sim = menuBar()->addMenu(tr("&Simulation"));
    QAction* run = addAction(sim, QStringLiteral("Run"), tr("&Run"), QKeySequence(Qt::Key_F5));
    run->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
    connect(run, &QAction::triggered, controller_, &SimulationController::run);
    QAction* pause = addAction(sim, QStringLiteral("Pause"), tr("&Pause"), QKeySequence(Qt::Key_F7));
    pause->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
    connect(pause, &QAction::triggered, controller_, &SimulationController::pause);
    QAction* step = addAction(sim, QStringLiteral("Step"), tr("S&tep"), QKeySequence(Qt::Key_F8));
    step->setIcon(style()->standardIcon(QStyle::SP_MediaSeekForward));
    step->setToolTip(tr("Step one output interval (F8)"));
    connect(step, &QAction::triggered, controller_, &SimulationController::step);
    QAction* reset = addAction(sim, QStringLiteral("Reset"), tr("R&eset"), QKeySequence(Qt::CTRL | Qt::Key_R));
    reset->setIcon(style()->standardIcon(QStyle::SP_MediaSkipBackward));
    reset->setToolTip(tr("Back to the state before the run (Ctrl+R)"));
    connect(reset, &QAction::triggered, controller_, &SimulationController::reset);
    connect(reset, &QAction::triggered, viewport_, &ViewportWidget::frameAll);  // after the reset
    QAction* replay = addAction(sim, QStringLiteral("Replay"), tr("Re&play Samples"),
                                QKeySequence(Qt::SHIFT | Qt::Key_F5));
    replay->setIcon(style()->standardIcon(QStyle::SP_MediaSeekBackward));
    replay->setToolTip(tr("Show the samples again from the one on the timeline (Shift+F5)"));
    connect(replay, &QAction::triggered, controller_, &SimulationController::replay);
    sim->addSeparator();
    QAction* realTime = addAction(sim, QStringLiteral("RealTime"), tr("Play in Real &Time"));
    realTime->setCheckable(true);
    realTime->setChecked(controller_->realTime());
    realTime->setToolTip(tr("Show samples no faster than simulated time passes"));
    connect(realTime, &QAction::toggled, controller_, &SimulationController::setRealTime);

    QMenu* tools = menuBar()->addMenu(tr("&Tools"));
    QAction* equilibrate = addAction(tools, QStringLiteral("Equilibrate"), tr("&Equilibrate"),
                                     QKeySequence(Qt::Key_F6));
    equilibrate->setIcon(style()->standardIcon(QStyle::SP_DialogApplyButton));
    equilibrate->setToolTip(tr("Equilibrate the posture shown (F6)"));
    connect(equilibrate, &QAction::triggered, this, &MainWindow::equilibrate);
    QAction* stability = addAction(tools, QStringLiteral("Stability"), tr("&Stability Analysis"),
                                   QKeySequence(Qt::SHIFT | Qt::Key_F6));
    connect(stability, &QAction::triggered, this, &MainWindow::analyzeStability);
    QAction* mostStable =
        addAction(tools, QStringLiteral("MostStable"), tr("&Most Stable Equilibrium…"));
    mostStable->setToolTip(
        tr("Sample the activation patterns that hold the posture and apply the most stable"));
    connect(mostStable, &QAction::triggered, this, &MainWindow::findMostStableEquilibrium);
    QAction* atlas = addAction(tools, QStringLiteral("StabilityAtlas"), tr("Stability &Atlas…"));
    atlas->setToolTip(tr("F6 and the stability analysis over a grid of postures, as a heat map"));
    connect(atlas, &QAction::triggered, this, [this] {
        atlas_->show();
        atlas_->raise();
    });
    modelActions_ << run << pause << step << reset << replay << equilibrate << stability
                  << mostStable << atlas;

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    QAction* guide =
        addAction(help, QStringLiteral("Guide"), tr("Sinew &Guide"), QKeySequence::HelpContents);
    guide->setToolTip(
        tr("The desktop application's guide (docs/gui.md): the window, the tutorial step by step, "
           "menus and shortcuts"));
    connect(guide, &QAction::triggered, this, [this] { openGuide(QStringLiteral("gui.md")); });
    connect(addAction(help, QStringLiteral("UserGuide"), tr("&Command-Line Tutorial")),
            &QAction::triggered, this, [this] { openGuide(QStringLiteral("user-guide.md")); });
    connect(addAction(help, QStringLiteral("BodyFileReference"), tr("&Body File Reference")),
            &QAction::triggered, this, [this] { openGuide(QStringLiteral("body-file.md")); });
    help->addSeparator();
    connect(addAction(help, QStringLiteral("About"), tr("&About Sinew")), &QAction::triggered, this,
            &MainWindow::showAbout);
}

void MainWindow::createToolBar() {
    QToolBar* bar = simulationBar_ = addToolBar(tr("Simulation"));
    bar->setObjectName(QStringLiteral("SimulationToolBar"));
    bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    for (const char* name : {"Run", "Pause", "Step", "Reset"}) bar->addAction(action(QString::fromLatin1(name)));
    bar->addSeparator();
    bar->addWidget(new QLabel(tr(" Duration: "), bar));
    duration_ = new QDoubleSpinBox(bar);
    duration_->setObjectName(QStringLiteral("Duration"));
    duration_->setRange(0.001, 1e6);
    duration_->setDecimals(3);
    duration_->setSuffix(tr(" s"));
    duration_->setKeyboardTracking(false);
    duration_->setToolTip(tr("Parameters/SimulationDuration: how long Run simulates"));
    bar->addWidget(duration_);
    connect(duration_, &QDoubleSpinBox::valueChanged, this, &MainWindow::durationEdited);
    integrator_ = new QComboBox(bar);
    integrator_->setObjectName(QStringLiteral("Integrator"));
    for (const auto& name : model::integratorNames()) integrator_->addItem(QString::fromStdString(name));
    integrator_->setToolTip(
        tr("Parameters/Integrator: Automatic is Radau5 (implicit) for a "
           "model with muscles, which they make stiff, and DormandPrince54 "
           "for one without"));
    bar->addWidget(integrator_);
    connect(integrator_, &QComboBox::activated, this, &MainWindow::integratorEdited);
    bar->addSeparator();
    bar->addAction(action(QStringLiteral("Equilibrate")));
    bar->addAction(action(QStringLiteral("FrameAll")));

    // The timeline on a row of its own, across the window: never pushed out of sight.
    bar = timelineBar_ = new QToolBar(tr("Timeline"), this);
    bar->setObjectName(QStringLiteral("TimelineToolBar"));
    bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    time_ = new QLabel(bar);
    time_->setObjectName(QStringLiteral("SimulatedTime"));
    time_->setMinimumWidth(110);
    time_->setToolTip(tr("Simulated time of the state shown"));
    bar->addWidget(time_);
    timeline_ = new QSlider(Qt::Horizontal, bar);
    timeline_->setObjectName(QStringLiteral("Timeline"));
    timeline_->setMinimumWidth(200);
    timeline_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    timeline_->setToolTip(tr("The samples of the runs since the last reset (or of the opened "
                             "file): drag to show one"));
    bar->addWidget(timeline_);
    connect(timeline_, &QSlider::valueChanged, controller_, &SimulationController::showSample);
    connect(timeline_, &QSlider::sliderPressed, controller_, &SimulationController::stopReplay);
    bar->addAction(action(QStringLiteral("Replay")));
    bar->addAction(action(QStringLiteral("RealTime")));
}

// ---------------------------------------------------------------------------------------
// State shown

void MainWindow::updateTitle() {
    setWindowTitle(session_->hasModel() ? tr("%1[*] — Sinew").arg(session_->displayName())
                                        : tr("Sinew"));
    setWindowModified(session_->isModified());
}

void MainWindow::updateActions() {
    const bool model = session_->hasModel();
    for (QAction* a : modelActions_) a->setEnabled(model);
    const bool running = controller_->isRunning();
    action(QStringLiteral("Run"))->setEnabled(model && !running);
    action(QStringLiteral("Pause"))->setEnabled(running);
    action(QStringLiteral("Step"))->setEnabled(model && !running);
    const bool replaying = controller_->isReplaying();
    action(QStringLiteral("Pause"))->setEnabled(running || replaying);
    const int samples = static_cast<int>(controller_->samples().size());
    action(QStringLiteral("Replay"))->setEnabled(model && !running && !replaying && samples > 1);
    updateTimeline();
    action(QStringLiteral("ExportResults"))->setEnabled(model && !controller_->samples().empty());
    duration_->setEnabled(model);
    integrator_->setEnabled(model && !controller_->isRunning());
}

void MainWindow::updateTime() {
    time_->setText(tr(" t = %1 s ").arg(session_->hasModel() ? controller_->time() : 0.0, 0, 'f', 3));
    const QSignalBlocker block(duration_);
    duration_->setValue(controller_->duration() > 0 ? controller_->duration() : 1.0);
    if (const model::Model* m = session_->model())
        integrator_->setCurrentText(QString::fromStdString(m->parameters.integrator));
    if (!controller_->isRunning())
        action(QStringLiteral("ExportResults"))->setEnabled(session_->hasModel() && !controller_->samples().empty());
}

void MainWindow::showSimulationStatus(bool stateChanged) {
    // The simulation's message names the time the toolbar shows and follows it; a message
    // shown since (another action's) is left alone.
    const bool ours =
        !simulationStatus_.isEmpty() && statusBar()->currentMessage() == simulationStatus_;
    if (!stateChanged && !ours) return;
    const QString t = QString::number(controller_->time(), 'f', 3);
    QString text;
    switch (controller_->state()) {
        case SimulationController::State::Running: text = tr("Simulating…"); break;
        case SimulationController::State::Paused:
            text = tr("Simulation paused; showing t = %1 s").arg(t);
            break;
        case SimulationController::State::Finished:
            text = controller_->lastStatus() == dynamics::RunStatus::Failed
                       ? tr("Simulation failed (see the log); showing t = %1 s").arg(t)
                       : tr("Simulation finished; showing t = %1 s").arg(t);
            break;
        case SimulationController::State::Idle: break;
    }
    if (const double f = controller_->shownPushForce(); f > 0 && !text.isEmpty())
        text += tr("; mouse push %1 N").arg(f, 0, 'f', 2);
    if (text.isEmpty()) {
        if (ours) statusBar()->clearMessage();
        simulationStatus_.clear();
    } else if (text != statusBar()->currentMessage()) {
        statusBar()->showMessage(text);
        simulationStatus_ = text;
    }
}

void MainWindow::updateTimeline() {
    if (!timeline_) return;
    const int n = static_cast<int>(controller_->samples().size());
    const QSignalBlocker block(timeline_);  // following the controller is not a request
    timeline_->setRange(0, std::max(0, n - 1));
    timeline_->setValue(std::max(0, controller_->shownSample()));
    timeline_->setEnabled(session_->hasModel() && n > 1 && !controller_->isRunning());
}

void MainWindow::durationEdited() {
    const model::Model* m = session_->model();
    const double v = duration_->value();
    if (!m || std::abs(v - m->parameters.simulationDuration) < 1e-12) return;
    session_->applyEdit(tr("Set SimulationDuration"),
                        [v](io::Document& doc) { return model::setSimulationDuration(doc, v); });
    updateTime();
}

void MainWindow::integratorEdited() {
    const model::Model* m = session_->model();
    const std::string name = integrator_->currentText().toStdString();
    if (!m || name == m->parameters.integrator) return;
    session_->applyEdit(tr("Set Integrator"),
                        [name](io::Document& doc) { return model::setIntegrator(doc, name); });
    updateTime();
}

// ---------------------------------------------------------------------------------------
// Files

QString MainWindow::dialogFolder() const {
    if (session_->hasModel() && !session_->filePath().isEmpty())
        return QFileInfo(session_->filePath()).absolutePath();
    const QStringList recent = recentFiles();
    return recent.isEmpty() ? QString() : QFileInfo(recent.first()).absolutePath();
}

bool MainWindow::maybeSave() {
    if (!session_->isModified()) return true;
    switch (prompts_->askSaveChanges(this, session_->displayName())) {
        case UserPrompts::SaveChoice::Save: return save();
        case UserPrompts::SaveChoice::Discard: return true;
        case UserPrompts::SaveChoice::Cancel: return false;
    }
    return false;
}

void MainWindow::openDialog() {
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Open Body File"), dialogFolder(),
        tr("Neuromechanic files (*.nmcb *.nmco);;Body files (*.nmcb);;Output files (*.nmco);;All files (*)"));
    if (!path.isEmpty()) openFile(path);
}

bool MainWindow::openFile(const QString& path) {
    QString error;
    const bool ok = busy(statusBar(), tr("Opening %1…").arg(path), [&] {
        return session_->open(
            path, [this] { return maybeSave(); }, &error);
    });
    if (ok) {
        addRecentFile(QFileInfo(path).absoluteFilePath());
        statusBar()->showMessage(tr("Opened %1").arg(path), 5000);
    } else if (!error.isEmpty()) {  // (empty: the user kept the model they had)
        statusBar()->showMessage(tr("%1 was not opened; see the log").arg(path), 8000);
        log_->show();
        log_->raise();
        // A recent file that no longer opens leaves the list.
        const QString absolute = QFileInfo(path).absoluteFilePath();
        QStringList files = recentFiles();
        const bool wasRecent = files.removeAll(absolute) > 0;
        if (wasRecent) {
            QSettings().setValue(QString::fromLatin1(kRecentKey), files);
            updateRecentMenu();
        }
        QString lines = error.section('\n', 0, 7);
        if (error.count('\n') > 7) lines += tr("\n… (the log has them all)");
        prompts_->showError(
            this, tr("Open"),
            tr("%1 was not opened%2.\n\n%3")
                    .arg(QDir::toNativeSeparators(absolute),
                         session_->hasModel() ? tr("; %1 stays open").arg(session_->displayName())
                                              : QString(),
                         lines) +
                (wasRecent ? tr("\n\nIt was removed from File → Open Recent.") : QString()));
    }
    return ok;
}

bool MainWindow::save() {
    if (!session_->hasModel()) return false;
    if (session_->filePath().isEmpty()) {
        saveAsDialog();
        return !session_->isModified();
    }
    QString error;
    if (!session_->save({}, &error)) {
        prompts_->showError(this, tr("Save"), tr("The file was not saved: %1").arg(error));
        return false;
    }
    statusBar()->showMessage(tr("Saved %1").arg(session_->filePath()), 5000);
    return true;
}

bool MainWindow::saveAs(const QString& path) {
    QString error;
    if (!session_->save(path, &error)) {
        prompts_->showError(this, tr("Save As"), tr("The file was not saved: %1").arg(error));
        return false;
    }
    addRecentFile(QFileInfo(path).absoluteFilePath());
    statusBar()->showMessage(tr("Saved %1").arg(path), 5000);
    return true;
}

void MainWindow::saveAsDialog() {
    if (!session_->hasModel()) return;
    QString path = QFileDialog::getSaveFileName(this, tr("Save Body File As"),
                                                session_->filePath().isEmpty() ? dialogFolder() : session_->filePath(),
                                                tr("Body files (*.nmcb);;Output files (*.nmco)"));
    if (path.isEmpty()) return;
    if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".nmcb");
    saveAs(path);
}

bool MainWindow::closeModel() {
    if (!session_->hasModel()) return true;
    if (!maybeSave()) return false;
    session_->close();
    statusBar()->showMessage(tr("Closed"), 3000);
    return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    controller_->stop();
    QSettings settings;
    settings.setValue(QStringLiteral("geometry"), saveGeometry());
    settings.setValue(QStringLiteral("windowState"), saveState());
    event->accept();
}

QStringList MainWindow::recentFiles() const {
    return QSettings().value(QString::fromLatin1(kRecentKey)).toStringList();
}

void MainWindow::addRecentFile(const QString& path) {
    QStringList files = recentFiles();
    files.removeAll(path);
    files.prepend(path);
    while (files.size() > kMaxRecentFiles) files.removeLast();
    QSettings().setValue(QString::fromLatin1(kRecentKey), files);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    recentMenu_->clear();
    const QStringList files = recentFiles();
    int n = 0;
    for (const QString& f : files) {
        // The name, then its folder (home as ~), so two files of one name can be told apart.
        QString folder = QDir::toNativeSeparators(QFileInfo(f).absolutePath());
        const QString home = QDir::toNativeSeparators(QDir::homePath());
        if (folder.startsWith(home + QDir::separator()) || folder == home)
            folder.replace(0, home.size(), QStringLiteral("~"));
        folder = fontMetrics().elidedText(folder, Qt::ElideMiddle, 360);
        QAction* a = recentMenu_->addAction(
            tr("&%1 %2   (%3)").arg(++n).arg(QFileInfo(f).fileName(), folder));
        a->setToolTip(f);
        a->setStatusTip(f);
        connect(a, &QAction::triggered, this, [this, f] { openFile(f); });
    }
    if (files.isEmpty()) recentMenu_->addAction(tr("(none)"))->setEnabled(false);
    recentMenu_->addSeparator();
    QAction* clear = recentMenu_->addAction(tr("Clear Recent Files"));
    clear->setEnabled(!files.isEmpty());
    connect(clear, &QAction::triggered, this, [this] {
        QSettings().remove(QString::fromLatin1(kRecentKey));
        updateRecentMenu();
    });
}

bool MainWindow::exportScreenshot(const QString& path, const QSize& size, QString* error) {
    if (!session_->hasModel()) {
        if (error) *error = tr("no model is open");
        return false;
    }
    const render::Image image = busy(statusBar(), tr("Rendering %1 × %2…").arg(size.width()).arg(size.height()),
                                     [&] { return viewport_->renderImage(size.width(), size.height()); });
    std::string why;
    if (image.empty()) why = viewport_->renderer()->error().toStdString();
    else if (render::writePng(image, path.toStdString(), &why)) why.clear();
    if (image.empty() || !why.empty()) {
        if (error) *error = QString::fromStdString(why);
        log_->append(tr("error: cannot export %1: %2").arg(path, QString::fromStdString(why)));
        return false;
    }
    log_->append(tr("wrote %1 (%2x%3)").arg(path).arg(size.width()).arg(size.height()));
    statusBar()->showMessage(tr("Wrote %1").arg(path), 5000);
    return true;
}

void MainWindow::exportScreenshotDialog() {
    if (!session_->hasModel()) return;
    const QFileInfo info(session_->filePath());
    ScreenshotDialog dialog(viewport_->frameSize(),
                            info.absolutePath() + '/' + info.completeBaseName() + QStringLiteral(".png"), this);
    if (dialog.exec() != QDialog::Accepted) return;
    QString error;
    if (!exportScreenshot(dialog.path(), dialog.imageSize(), &error))
        prompts_->showError(this, tr("Export Screenshot"), tr("Cannot write %1:\n%2").arg(dialog.path(), error));
}

bool MainWindow::exportResults(const QString& path, QString* error) {
    const model::Model* m = session_->model();
    if (!m || controller_->samples().empty()) {
        if (error) *error = tr("there are no simulation results to export");
        return false;
    }
    const dynamics::Recording rec = controller_->recording();
    std::string why;
    const bool csv = path.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive);
    const bool ok = csv ? dynamics::writeCsv(path.toStdString(), rec, &why)
                        : dynamics::saveNmco(*session_->document(), rec, path.toStdString(), &why);
    if (!ok) {
        if (error) *error = QString::fromStdString(why);
        log_->append(tr("error: cannot write %1: %2").arg(path, QString::fromStdString(why)));
        return false;
    }
    log_->append(tr("wrote %1 (%2 samples)").arg(path).arg(rec.rows.size()));
    return true;
}

void MainWindow::exportResultsDialog() {
    const QFileInfo info(session_->filePath());
    QString path = QFileDialog::getSaveFileName(
        this, tr("Export Simulation Results"), info.absolutePath() + '/' + info.completeBaseName() + ".nmco",
        tr("Output files (*.nmco);;CSV tables (*.csv)"));
    if (path.isEmpty()) return;
    if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".nmco");
    QString error;
    if (!exportResults(path, &error))
        prompts_->showError(this, tr("Export Simulation Results"), tr("Cannot write %1:\n%2").arg(path, error));
}

void MainWindow::showPreferences() {
    PreferencesDialog dialog(prefs_, this);
    placeBesideView(&dialog);  // its changes show live in the view: keep the view in sight
    dialog.exec();
}

void MainWindow::placeBesideView(QWidget* dialog) const {
    dialog->adjustSize();
    const QRect view(viewport_->mapToGlobal(QPoint(0, 0)), viewport_->size());
    const QScreen* screen = this->screen();
    const QRect room = screen ? screen->availableGeometry() : QRect(0, 0, 1 << 15, 1 << 15);
    dialog->move(
        placeBeside(view, dialog->frameGeometry().size().expandedTo(dialog->sizeHint()), room));
}

QPoint MainWindow::placeBeside(const QRect& view, const QSize& dialog, const QRect& room) {
    // Right of the view (over the right docks or beyond), else left of it, else below it.
    const int top = std::clamp(view.top(), room.top(),
                               std::max(room.top(), room.bottom() + 1 - dialog.height()));
    if (view.right() + 8 + dialog.width() <= room.right() + 1) return {view.right() + 8, top};
    if (view.left() - 8 - dialog.width() >= room.left())
        return {view.left() - 8 - dialog.width(), top};
    return {std::clamp(view.left(), room.left(),
                       std::max(room.left(), room.right() + 1 - dialog.width())),
            std::min(view.bottom() + 8, std::max(room.top(), room.bottom() + 1 - dialog.height()))};
}

QUrl MainWindow::guideUrl(const QString& page) {
    // Beside the program (an installed copy: <prefix>/share/doc/sinew), else the sources'
    // docs folder this build came from.
    const QStringList folders = {
        QCoreApplication::applicationDirPath() + QStringLiteral("/../share/doc/sinew"),
        QStringLiteral(SINEW_DOCS_DIR)};
    for (const QString& folder : folders)
        if (QFileInfo::exists(folder + '/' + page))
            return QUrl::fromLocalFile(QFileInfo(folder + '/' + page).absoluteFilePath());
    return {};
}

bool MainWindow::openGuide(const QString& page) {
    const QUrl url = guideUrl(page);
    if (url.isEmpty() || !QDesktopServices::openUrl(url)) {
        prompts_->showError(
            this, tr("Sinew Guide"),
            url.isEmpty() ? tr("The guide (%1) is not installed with this copy of Sinew.").arg(page)
                          : tr("No program is set up to open %1.").arg(url.toLocalFile()));
        return false;
    }
    return true;
}

void MainWindow::showAbout() {
    QMessageBox::about(this, tr("About Sinew"),
                       tr("<b>Sinew</b> %1<br>A neuromechanical simulator: Neuromechanic body files, "
                          "Simbody dynamics, Zajac muscles, equilibration (Ipopt) and stability "
                          "analysis.<br><br>Preferences: %2")
                           .arg(QApplication::applicationVersion(), prefs_->path().toHtmlEscaped()));
}

// ---------------------------------------------------------------------------------------
// Model work

bool MainWindow::applyDofSetting(const QString& text, QString* error) {
    const model::Model* m = session_->model();
    auto fail = [&](const QString& why) {
        if (error) *error = why;
        return false;
    };
    if (!m) return fail(tr("no model is open"));
    model::DofSetting setting;
    std::string why;
    if (!model::parseDofSetting(text.trimmed().toStdString(), setting, &why))
        return fail(QString::fromStdString(why));
    const QString name = QString::fromStdString(setting.dof);
    const double v = setting.value;
    const auto ref = m->findDof(name.toStdString());
    if (!ref) return fail(tr("no degree of freedom named '%1'").arg(name));
    const std::string dof = m->dof(*ref).name;
    const double velocity = m->dof(*ref).velocity;
    return session_->applyEdit(tr("Set %1").arg(QString::fromStdString(dof)),
                               [dof, v, velocity](io::Document& doc) {
                                   return model::setDofState(doc, dof, v, velocity);
                               },
                               error);
}

std::vector<model::DofValue> MainWindow::dofStates(const dynamics::Simulation& sim) {
    std::vector<model::DofValue> state;
    for (int i = 0; i < sim.dofCount(); ++i)
        state.push_back({sim.dofName(i), sim.position(i), sim.velocity(i)});
    return state;
}

bool MainWindow::storeEquilibrium(const QString& label, const std::vector<model::DofValue>& state,
                                  const analysis::EquilibrationResult& result, QString* error) {
    return session_->applyEdit(
        label,
        [&](io::Document& doc) {
            return model::setDofStates(doc, state) && analysis::writeEquilibrium(result, doc);
        },
        error);
}

bool MainWindow::equilibrate() {
    if (!session_->hasModel()) return false;
    if (controller_->isRunning()) {  // which posture: ask
        using Choice = UserPrompts::RunningEquilibrateChoice;
        const Choice choice = prompts_->askEquilibrateDuringRun(this, controller_->runStartTime(),
                                                                controller_->time());
        if (choice == Choice::Cancel) return false;
        controller_->stop();
        if (choice == Choice::StartPosture && !controller_->showRunStart()) {
            log_->append(
                tr("error: the posture the run started from is not among its samples; nothing "
                   "was equilibrated"));
            return false;
        }
    }
    controller_->stop();  // equilibrate the state shown
    dynamics::Simulation* sim = session_->simulation();
    if (!sim) return false;
    const bool writeState = !session_->atDocumentState();
    struct Outcome {
        analysis::EquilibrationResult result;
        std::optional<analysis::StabilityReport> stability;
    };
    Outcome out = busy(statusBar(), tr("Equilibrating…"), [&] {
        Outcome o;
        o.result = analysis::equilibrate(*sim);
        if (o.result.solved()) o.stability = analysis::analyzeStability(*sim, withModeShapes());
        return o;
    });
    const analysis::EquilibrationResult& r = out.result;
    log_->append(QString::fromStdString(
        analysis::formatEquilibrationLog(r, out.stability ? &*out.stability : nullptr)));
    if (out.stability) plots_->setStability(*out.stability);
    if (!r.solved()) {
        // The message starts with its own verdict ("Infeasible: ..."): said once, and shown
        // where it cannot be missed.
        const QString message = QString::fromStdString(r.message);
        statusBar()->showMessage(tr("Not equilibrated. %1").arg(message.section('.', 0, 0)), 10000);
        log_->show();
        log_->raise();
        prompts_->showError(
            this, tr("Equilibrate"),
            tr("%1\n\nThe log shows the quadratic program, with the units of its rows.")
                .arg(message));
        return false;
    }
    // The positions the equilibrium holds go into the Document too when a run moved them.
    const std::vector<model::DofValue> state =
        writeState ? dofStates(*sim) : std::vector<model::DofValue>{};
    QString error;
    if (!storeEquilibrium(tr("Equilibrate"), state, r, &error)) {
        log_->append(tr("error: the equilibrium could not be stored: %1").arg(error));
        return false;
    }
    modes_->setReport(*out.stability);  // after the edit: the modes of the state it stored
    statusBar()->showMessage(tr("Equilibrated (%1): f = %2, max |acceleration| = %3")
                                 .arg(QString::fromLatin1(model::toString(r.type)))
                                 .arg(r.f, 0, 'g', 7)
                                 .arg(r.maxAccelerationAfter, 0, 'g', 3),
                             10000);
    return true;
}

bool MainWindow::equilibrateAtPosture(const QStringList& settings, const QString& label) {
    if (!session_->hasModel()) return false;
    QUndoStack* undo = session_->undoStack();
    const std::string before = session_->document()->toString();
    undo->beginMacro(label);
    QString error;
    bool posed = true;
    for (const QString& s : settings)
        if (!(posed = applyDofSetting(s, &error))) break;
    // F6 that fails (a posture the muscles cannot hold) keeps the posture: its dialog says why.
    const bool ok = posed && equilibrate();
    if (!posed) log_->append(tr("error: %1: %2").arg(label, error));
    undo->endMacro();
    // A setting refused (the DOFs set before it are put back), or nothing changed: no step.
    const bool unchanged = session_->document()->toString() == before;
    if ((!posed || unchanged) && undo->index() > 0) {
        const QUndoCommand* macro = undo->command(undo->index() - 1);
        if (macro && macro->text() == label && (!posed || macro->childCount() == 0)) {
            // Undone, then dropped: QUndoStack deletes an obsolete command instead of
            // redoing it.
            undo->undo();
            const_cast<QUndoCommand*>(undo->command(undo->index()))->setObsolete(true);
            undo->redo();
        }
    }
    return ok;
}

bool MainWindow::analyzeStability() {
    if (!session_->hasModel()) return false;
    controller_->stop();
    dynamics::Simulation* sim = session_->simulation();
    if (!sim) return false;
    const analysis::StabilityReport report = busy(statusBar(), tr("Analysing stability…"), [&] {
        return analysis::analyzeStability(*sim, withModeShapes());
    });
    log_->append(QString::fromStdString(analysis::formatStability(report)));
    plots_->setStability(report);
    modes_->setReport(report);
    statusBar()->showMessage(report.atEquilibrium ? tr("Stability analysis done")
                                                  : tr("Stability analysis done (not at an equilibrium)"),
                             5000);
    return true;
}

bool MainWindow::findMostStableEquilibrium() {
    if (!session_->hasModel()) return false;
    controller_->stop();
    dynamics::Simulation* sim = session_->simulation();
    const model::Model* m = session_->model();
    if (!sim || !m) return false;
    if (!prompts_->askPatternStudy(this, patternStudy_)) return false;
    // The posture shown, which a run may have moved from the Document's: studied, and
    // written with the pattern (as F6 does).
    model::Model shown = *m;
    const std::vector<model::DofValue> state =
        session_->atDocumentState() ? std::vector<model::DofValue>{} : dofStates(*sim);
    for (const model::DofValue& s : state)
        if (const auto ref = shown.findDof(s.dof)) {
            shown.dof(*ref).position = s.position;
            shown.dof(*ref).velocity = s.velocity;
        }
    analysis::PatternStudyOptions options;
    options.samples = patternStudy_.samples;
    options.sampler.seed = patternStudy_.seed;
    options.refine = patternStudy_.refine;
    analysis::PatternStudy study;
    const bool finished =
        runWithProgress(this, tr("Most Stable Equilibrium"),
                        tr("Sampling %1 activation patterns and analysing each one's stability…")
                            .arg(options.samples),
                        [&](WorkProgress& progress) {
                            options.progress = [&progress](std::size_t done, std::size_t total) {
                                progress.total = total;
                                progress.done = done;
                            };
                            options.stop = &progress.stop;
                            study = analysis::studyActivationPatterns(shown, options);
                        });
    if (!study.error.empty()) {
        const QString message = QString::fromStdString(study.error);
        log_->append(tr("error: Most Stable Equilibrium: %1").arg(message));
        prompts_->showError(this, tr("Most Stable Equilibrium"), message);
        return false;
    }
    log_->append(QString::fromStdString(
        analysis::formatPatternStudy(study, session_->filePath().toStdString())));
    if (!finished) {  // Cancel changes nothing; what was sampled stays in the log
        log_->append(tr("Cancelled after %1 of %2 patterns: the model was not changed.")
                         .arg(study.computed)
                         .arg(study.patterns.size()));
        statusBar()->showMessage(tr("Most Stable Equilibrium cancelled"), 10000);
        return false;
    }
    if (!study.best.solved()) {
        log_->append(tr("error: no pattern could be analysed; the model was not changed"));
        return false;
    }
    QString error;
    if (!storeEquilibrium(tr("Most Stable Equilibrium"), state, study.best, &error)) {
        log_->append(tr("error: the pattern could not be stored: %1").arg(error));
        return false;
    }
    const bool refined = study.refinement.improved;
    const analysis::PatternResult& chosen = refined ? study.refinement.after
                                            : study.mostStable < study.patterns.size()
                                                ? study.patterns[study.mostStable]
                                                : study.f6;
    analyzeStability();  // the chosen pattern's table in the log and the eigenvalue plot
    statusBar()->showMessage(
        tr("Most stable of %1 patterns%2: max Re(λ) = %3 1/s, %4 unstable modes (F6's: %5 1/s)")
            .arg(study.computed)
            .arg(refined ? tr(", refined") : QString())
            .arg(chosen.maxRealPart, 0, 'g', 4)
            .arg(chosen.unstableModes)
            .arg(study.f6.maxRealPart, 0, 'g', 4),
        15000);
    return true;
}

}  // namespace sinew::gui
