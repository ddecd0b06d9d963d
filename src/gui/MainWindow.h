#pragma once
// The main window: the 3-D view in the centre; docks for the model tree, the log, the
// degrees of freedom, the equilibration editor and the undo history; File, Edit, View,
// Simulation, Tools and Help menus; the simulation toolbar. All model state lives in the
// ModelSession; the window wires the widgets to it.
#include <QMainWindow>
#include <QStringList>
#include <memory>
#include <vector>

#include "UserPrompts.h"

class QAction;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QMenu;
class QProgressBar;
class QSlider;
class QToolBar;
class QUrl;
class QDockWidget;

namespace sinew::analysis {
struct EquilibrationResult;
}
namespace sinew::dynamics {
class Simulation;
}
namespace sinew::model {
struct DofValue;
}

namespace sinew::gui {

class AtlasDock;
class EquilibrationEditor;
class InspectorDock;
class JointEditor;
class LiveEquilibrator;
class LogDock;
class ModelBuilder;
class ModeDock;
class PlotDock;
class ModelSession;
class ModelTreeDock;
class PreferencesStore;
class SimulationController;
class UserPrompts;
class ViewportWidget;

struct MainWindowOptions {
    QString preferencesPath;                // empty: render::defaultPreferencesPath()
    std::shared_ptr<UserPrompts> prompts;   // null: message boxes
    bool restoreWindowState = true;         // window geometry and docks from QSettings
};

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(MainWindowOptions options = {}, QWidget* parent = nullptr);
    ~MainWindow() override;

    ModelSession* session() const { return session_; }
    PreferencesStore* preferences() const { return prefs_; }
    SimulationController* simulation() const { return controller_; }
    ModelTreeDock* modelTree() const { return tree_; }
    InspectorDock* inspector() const { return inspector_; }
    ModelBuilder* builder() const { return builder_; }
    ViewportWidget* viewport() const { return viewport_; }
    LogDock* log() const { return log_; }
    PlotDock* plots() const { return plots_; }
    ModeDock* modes() const { return modes_; }
    JointEditor* jointEditor() const { return joints_; }
    EquilibrationEditor* equilibrationEditor() const { return equilibration_; }
    LiveEquilibrator* liveEquilibrator() const { return live_; }
    AtlasDock* atlas() const { return atlas_; }
    // Menu and toolbar actions by object name ("Open", "Save", "Undo", "Equilibrate", "Run",
    // "Pause", "Step", "Reset", ...); null for an unknown name.
    QAction* action(const QString& name) const;
    QDoubleSpinBox* durationBox() const { return duration_; }
    QComboBox* integratorBox() const { return integrator_; }
    QLabel* timeLabel() const { return time_; }
    QSlider* timeline() const { return timeline_; }
    void setPrompts(std::shared_ptr<UserPrompts> prompts);

    // Opens a body file. A file that fails to load shows its diagnostics in the log and the
    // current model stays; unsaved changes are asked about before the new file replaces it.
    bool openFile(const QString& path);
    bool save();
    bool saveAs(const QString& path);
    // Closes the model (asking about unsaved changes); false when the user cancelled.
    bool closeModel();
    // The view at width x height through the same renderer, written as PNG.
    bool exportScreenshot(const QString& path, const QSize& size, QString* error = nullptr);
    // Tools -> Equilibrate: equilibration and stability at the current state, the log, and
    // the new synapses in the Document as one undoable edit.
    bool equilibrate();
    bool analyzeStability();
    // Tools -> Most Stable Equilibrium: the activation-pattern study at the posture shown
    // (the settings asked through the prompts), its distribution in the log, and the most
    // stable pattern in the Document as one undoable edit. False when nothing was applied.
    bool findMostStableEquilibrium();
    // "link1rz=20deg", "link1rz=0.35" (radians), "base1ty=0.1": sets a DOF's position.
    bool applyDofSetting(const QString& text, QString* error = nullptr);
    // Sets DOFs (applyDofSetting's texts) and equilibrates there (F6), as one undo step
    // named `label` (the atlas dock's click on a cell). False when a setting or F6 failed.
    bool equilibrateAtPosture(const QStringList& settings, const QString& label);
    bool exportResults(const QString& path, QString* error = nullptr);
    QStringList recentFiles() const;
    // Help: a page of the docs folder ("gui.md"), as a file URL (empty when not installed),
    // and opening it with the desktop's program for it.
    static QUrl guideUrl(const QString& page);
    // Where a dialog of that size goes so it does not cover the view (all global pixels):
    // right of it, else left of it, else below it, within the screen's room.
    static QPoint placeBeside(const QRect& view, const QSize& dialog, const QRect& room);
    bool openGuide(const QString& page);

    // View -> Reset Layout: every dock and toolbar back in its place, at its default size.
    void resetLayout();

protected:
    void closeEvent(QCloseEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    bool event(QEvent* event) override;

private:
    void createActions();
    void createMenus();
    void createToolBar();
    void createDocks();
    QList<QDockWidget*> docks() const;
    QDockWidget* dockIn(Qt::DockWidgetArea area) const;  // a visible, docked one, or null
    void applyLayoutPolicy();
    // The widths of the left and right dock areas and the height of the bottom one (pixels).
    struct DockSizes {
        int left = 330, right = 480, bottom = 260;
    };
    DockSizes currentDockSizes() const;
    void updateTitle();
    void updateActions();
    void updateTime();
    void updateTimeline();
    // The status bar's message for the simulation's state and the time shown.
    void showSimulationStatus(bool stateChanged);
    void updateRecentMenu();
    void addRecentFile(const QString& path);
    // Asks about unsaved changes; false when the user cancelled.
    bool maybeSave();
    void openDialog();
    void saveAsDialog();
    void exportScreenshotDialog();
    void exportResultsDialog();
    void showPreferences();
    // Moves a dialog that changes the view live next to it, not over it.
    void placeBesideView(QWidget* dialog) const;
    void showAbout();
    void durationEdited();
    void integratorEdited();
    QAction* addAction(QMenu* menu, const QString& name, const QString& text,
                       const QKeySequence& shortcut = {});
    QString dialogFolder() const;
    // Every DOF's position and velocity in sim: what F6 and the pattern study write into the
    // Document with their result when a run moved the state from the Document's.
    static std::vector<model::DofValue> dofStates(const dynamics::Simulation& sim);
    // The equilibrium and those states in the Document, one undo step named `label`.
    bool storeEquilibrium(const QString& label, const std::vector<model::DofValue>& state,
                          const analysis::EquilibrationResult& result, QString* error);

    ModelSession* session_;
    PreferencesStore* prefs_;
    SimulationController* controller_;
    std::shared_ptr<UserPrompts> prompts_;
    PatternStudySettings patternStudy_;  // the last settings of Most Stable Equilibrium
    ViewportWidget* viewport_;
    ModelTreeDock* tree_;
    InspectorDock* inspector_;
    ModelBuilder* builder_ = nullptr;
    LogDock* log_;
    PlotDock* plots_;
    ModeDock* modes_;
    JointEditor* joints_;
    EquilibrationEditor* equilibration_;
    LiveEquilibrator* live_ = nullptr;
    AtlasDock* atlas_;
    QDockWidget* history_;
    QMenu* recentMenu_ = nullptr;
    QDoubleSpinBox* duration_ = nullptr;
    QComboBox* integrator_ = nullptr;
    QLabel* time_ = nullptr;
    QSlider* timeline_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QList<QAction*> modelActions_;  // enabled only while a model is open
    QString simulationStatus_;      // the status bar's simulation message, while shown
    QToolBar* simulationBar_ = nullptr;
    QToolBar* timelineBar_ = nullptr;
    DockSizes preferred_;  // the user's (or the default) dock sizes
    DockSizes applied_;    // what the layout policy last left
    bool applying_ = false, layoutPending_ = false;
};

}  // namespace sinew::gui
