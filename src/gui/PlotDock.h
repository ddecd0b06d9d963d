#pragma once
// Plots of the samples (the runs since the last reset, or an opened .nmco's): joint
// positions, joint velocities, muscle forces or activations, neuron outputs (what their
// constant and feedback synapses sum to, saturated), or perturbations (each one's shape
// value, the `<name>_value` column of a recording), one curve per unlocked DOF, muscle,
// neuron or perturbation, against time or against a joint's angle, with a cursor at the sample
// shown. Every curve has its own colour and an entry in the legend beside the plot that shows or
// hides it; the axes tick at round values (1, 2 or 5 times a power of ten). The last few
// runs (before the last resets) are drawn behind as dashed curves of the same colours, for
// comparison. Clicking a plot shows the sample nearest the click. Curves grow as a run
// reports its samples. And the eigenvalues of the last stability analysis in the complex
// plane, stable and unstable apart.
#include <QDockWidget>
#include <QElapsedTimer>
#include <QList>
#include <QSet>
#include <QString>
#include <deque>
#include <string>
#include <vector>

#include "sinew/analysis/Stability.h"

class QChart;
class QChartView;
class QCheckBox;
class QComboBox;
class QLabel;
class QLineSeries;
class QListWidget;
class QScatterSeries;
class QTimer;
class QValueAxis;

namespace sinew::gui {

class ModelSession;
class SimulationController;

class PlotDock : public QDockWidget {
    Q_OBJECT
public:
    enum class Quantity {
        Positions,
        Velocities,
        Forces,
        Activations,
        Outputs,
        Perturbations,
        Eigenvalues
    };
    static constexpr int kMaxCurves = 16;  // more would be unreadable; the note says so

    PlotDock(ModelSession* session, SimulationController* controller, QWidget* parent = nullptr);

    Quantity quantity() const { return quantity_; }
    void setQuantity(Quantity q);
    QComboBox* quantityBox() const { return quantityBox_; }
    // The horizontal axis: "" for time, else an unlocked DOF whose position the curves are
    // drawn against. False for a name that is not one.
    const QString& abscissa() const { return abscissa_; }
    bool setAbscissa(const QString& dof);
    QComboBox* abscissaBox() const { return abscissaBox_; }
    QChart* chart() const { return chart_; }
    QChartView* chartView() const { return view_; }
    QValueAxis* horizontalAxis() const { return xAxis_; }
    QValueAxis* verticalAxis() const { return yAxis_; }
    // The current record's curves, one per DOF or muscle (hidden ones included).
    QList<QLineSeries*> curves() const { return curves_; }
    // The past runs' curves (dashed), for the curves shown.
    QList<QLineSeries*> overlays() const { return overlays_; }
    QListWidget* legend() const { return legend_; }
    QCheckBox* overlayBox() const { return overlayBox_; }
    // Shows or hides a curve, as its legend entry does; the choice outlives rebuilds.
    void setCurveVisible(const QString& name, bool visible);
    // The colour of curve i (distinct for every i < kMaxCurves).
    static QColor curveColor(int i);
    // A round tick step (1, 2 or 5 times a power of ten) for about `ticks` ticks over `range`.
    static double niceStep(double range, int ticks = 5);
    // Simulated time at the cursor, NaN when there is none.
    double cursorTime() const { return cursorTime_; }
    // The sample nearest time t (what a click shows against time), -1 when there are none.
    int sampleNearest(double t) const;
    // The sample whose point of a shown curve is nearest a chart position (what a click
    // shows against an angle), -1 when there are none.
    int sampleNearestPoint(const QPointF& chartPosition) const;
    // Writes the plot (and its legend) as a PNG (atomically); false with a message on failure.
    bool saveImage(const QString& path, QString* error) const;
    // Asks for a file name, then saves.
    void saveImageAs();

    // The eigenvalues to plot (from the last stability analysis); cleared with the model.
    void setStability(const analysis::StabilityReport& report);
    // Eigenvalues: the stable (Re < 0), unstable (Re > 0) and neutral (Re = 0) points.
    QList<QScatterSeries*> eigenvalueSeries() const { return points_; }

private:
    struct Curve {  // which entry of a Sample a curve plots
        QString name;
        int index = 0;     // into Sample::positions/velocities (state order), forces/activations
                           // (muscles) or outputs (neurons)
        double scale = 1;  // radians to degrees for rotations
    };
    struct Abscissa {
        int index = -1;  // into Sample::positions; -1: time
        double scale = 1;
    };
    void rebuild();        // every curve from the first sample
    void update();         // appends new samples, or rebuilds when they are not a continuation
    void rebuildOverlays();
    // The names of the current record's perturbations, taken when it starts, and kept with
    // it among the past runs (SimulationController::PastRun names DOFs, muscles and neurons).
    void trackRecordNames();
    void rebuildLegend();
    void rebuildAbscissaChoices();
    void moveCursor();
    void showEigenvalues();
    void fitAxes();
    void clearSeries();
    std::vector<Curve> curveSources() const;
    Abscissa abscissaSource() const;
    QString valueTitle() const;

    ModelSession* session_;
    SimulationController* controller_;
    Quantity quantity_ = Quantity::Positions;
    QString abscissa_;
    QComboBox* quantityBox_;
    QComboBox* abscissaBox_;
    QCheckBox* overlayBox_;
    QLabel* note_;
    QListWidget* legend_;
    QChart* chart_;
    QChartView* view_;
    QWidget* picture_;  // the plot and its legend: what Save Image writes
    QValueAxis* xAxis_;
    QValueAxis* yAxis_;
    QList<QLineSeries*> curves_;
    QList<QLineSeries*> overlays_;
    QList<QScatterSeries*> points_;
    std::vector<analysis::Mode> modes_;
    std::vector<Curve> sources_;
    QSet<QString> hidden_;  // curves the user switched off
    std::vector<std::string> recordPerturbations_;
    std::deque<std::vector<std::string>> pastPerturbations_;  // as controller_->pastRuns()
    std::size_t recordedSamples_ = 0;
    QLineSeries* cursor_;
    double cursorTime_;
    static constexpr int kRunRefreshMs = 50;  // 20 refreshes a second while a run goes
    QTimer* refreshTimer_ = nullptr;          // a refresh due while a run goes
    QElapsedTimer sinceUpdate_;               // since the curves last grew
    int plotted_ = 0;        // samples in the curves
    double lastTime_ = 0;    // time of the last one plotted
    // The extent of each curve's and overlay's points (axes fit the shown ones).
    struct Extent {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        void add(double x, double y);
    };
    std::vector<Extent> curveExtents_, overlayExtents_;
};

}  // namespace sinew::gui
