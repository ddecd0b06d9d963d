#pragma once
// The Modes dock: the modes of the last stability analysis (F6, Shift+F6) as a table (index,
// type, eigenvalue, doubling or halving time, period) and the selected mode's motion in the
// 3-D view. The unlocked DOFs move from the analysed state along the position part of the
// mode's shape (analysis::modeMotion), scaled so that the largest excursion is the amplitude
// (degrees; as `sinew render --mode --amplitude`, metres for a translation): an oscillatory
// mode at its own frequency, Re(p e^(i Im(lambda) t)); a real mode, whose motion keeps one
// direction, sweeping s = sin(2 pi t / kRealSweepPeriod) in [-1, 1].
//
// Display only: each pose is the session's Simulation put at the offsets for one snapshot
// and put back at once, drawn by ViewportWidget::showPose; the Document, the undo stack and
// the state the session shows are left as they are. The animation stops, and the view shows
// the analysed state again, when the selection is cleared, the dock is closed, the model
// changes (an edit, undo, another file: the table empties, its modes are another model's) or
// the state shown is another one (a run starts, a sample is shown: the table stays, disabled,
// until the analysed state is shown again, e.g. by Reset).
#include <QDockWidget>
#include <QElapsedTimer>
#include <QString>
#include <Eigen/Core>
#include <vector>

#include "sinew/analysis/ModeShape.h"
#include "sinew/analysis/Stability.h"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;
class QTimer;

namespace sinew::gui {

class ModelSession;
class SimulationController;
class ViewportWidget;

class ModeDock : public QDockWidget {
    Q_OBJECT
public:
    // A real mode has no period of its own: one sweep there and back in this time (s).
    static constexpr double kRealSweepPeriod = 2.0;
    static constexpr double kDefaultAmplitudeDegrees = 15;  // as `sinew render --amplitude`
    enum Column { IndexColumn, TypeColumn, RealColumn, ImaginaryColumn, TimeColumn, PeriodColumn };

    ModeDock(ModelSession* session, SimulationController* controller, ViewportWidget* viewport,
             QWidget* parent = nullptr);

    // The modes of a stability analysis (StabilityOptions::modeShapes on) of the session's
    // Simulation at its current state, the state the modes move about.
    void setReport(const analysis::StabilityReport& report);
    // Empties the table (the animation stops); `why` is shown in its place.
    void clear(const QString& why);
    bool hasReport() const { return hasReport_; }
    const analysis::StabilityReport& report() const { return report_; }

    QTableWidget* table() const { return table_; }
    QDoubleSpinBox* amplitudeBox() const { return amplitude_; }
    QPushButton* playButton() const { return play_; }
    QPushButton* stopButton() const { return stop_; }
    QLabel* caption() const { return caption_; }

    // The mode animated (0-based, the report's order), -1 when none.
    int shownMode() const { return shown_; }
    bool isPlaying() const;
    // The animation's time (s of play since the mode was selected, or as seek set it).
    double animationTime() const;
    // Shows the pose at animation time t (and plays on from there when playing).
    void seek(double t);
    // The motion of the mode shown (ModeMotion::dofs are the report's DOFs).
    const analysis::ModeMotion& motion() const { return motion_; }
    // The report's DOFs' offsets from the analysed state in the pose shown (zeros when none).
    const Eigen::VectorXd& shownOffsets() const { return offsets_; }
    // The argument of ModeMotion::offsets at time t: Im(lambda) t (rad) for an oscillatory
    // mode, sin(2 pi t / kRealSweepPeriod) for a real one.
    double phaseAt(double t) const;

public slots:
    void setPlaying(bool on);
    // Clears the selection: the animation stops and the view shows the analysed state.
    void stop();

private:
    void selectionChanged();
    void amplitudeChanged();
    void tick();
    void showPoseAt(double t, bool moving);
    void endAnimation();  // the view back to the session's state
    // The session shows the state analysed (no run has it, the same time, positions and
    // velocities).
    bool atAnalysedState() const;
    void checkStateShown();  // the table enabled only there

    ModelSession* session_;
    SimulationController* controller_;
    ViewportWidget* viewport_;
    QTableWidget* table_;
    QDoubleSpinBox* amplitude_;
    QPushButton* play_;
    QPushButton* stop_;
    QLabel* caption_;
    QTimer* timer_;
    QElapsedTimer clock_;  // since the last play or seek
    double base_ = 0;      // animation time at that moment (s)

    bool hasReport_ = false;
    analysis::StabilityReport report_;
    std::vector<int> dofIndex_;                   // the report's DOFs in the Simulation
    std::vector<double> positions_, velocities_;  // the analysed state (every DOF)
    double time_ = 0;                             // and its time
    int shown_ = -1;
    analysis::ModeMotion motion_;
    Eigen::VectorXd offsets_;
};

}  // namespace sinew::gui
