#pragma once
// Plots of the samples against time (the runs since the last reset, or an opened .nmco's):
// joint positions, joint velocities, muscle forces or activations, one curve per unlocked
// DOF or muscle, with a cursor at the sample shown. Clicking a plot shows the sample nearest
// that time. Curves grow as a run reports its samples. And the eigenvalues of the last
// stability analysis in the complex plane, stable and unstable apart.
#include <QDockWidget>
#include <QList>
#include <QString>
#include <vector>

#include "sinew/analysis/Stability.h"

class QChart;
class QChartView;
class QComboBox;
class QLabel;
class QLineSeries;
class QScatterSeries;
class QValueAxis;

namespace sinew::gui {

class ModelSession;
class SimulationController;

class PlotDock : public QDockWidget {
    Q_OBJECT
public:
    enum class Quantity { Positions, Velocities, Forces, Activations, Eigenvalues };
    static constexpr int kMaxCurves = 16;  // more would be unreadable; the title says so

    PlotDock(ModelSession* session, SimulationController* controller, QWidget* parent = nullptr);

    Quantity quantity() const { return quantity_; }
    void setQuantity(Quantity q);
    QComboBox* quantityBox() const { return quantityBox_; }
    QChart* chart() const { return chart_; }
    QList<QLineSeries*> curves() const { return curves_; }
    // Simulated time at the cursor, NaN when there is none.
    double cursorTime() const { return cursorTime_; }
    // The sample nearest time t (what a click shows), -1 when there are none.
    int sampleNearest(double t) const;
    // Writes the plot as a PNG (atomically); false with a message on failure.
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
        int index = 0;     // into Sample::positions/velocities (state order) or forces/activations
        double scale = 1;  // radians to degrees for rotations
    };
    void rebuild();        // every curve from the first sample
    void update();         // appends new samples, or rebuilds when they are not a continuation
    void moveCursor();
    void showEigenvalues();
    void fitAxes();
    std::vector<Curve> curveSources() const;

    ModelSession* session_;
    SimulationController* controller_;
    Quantity quantity_ = Quantity::Positions;
    QComboBox* quantityBox_;
    QLabel* note_;
    QChart* chart_;
    QChartView* view_;
    QValueAxis* timeAxis_;
    QValueAxis* valueAxis_;
    QList<QLineSeries*> curves_;
    QList<QScatterSeries*> points_;
    std::vector<analysis::Mode> modes_;
    std::vector<Curve> sources_;
    QLineSeries* cursor_;
    double cursorTime_;
    int plotted_ = 0;        // samples in the curves
    double lastTime_ = 0;    // time of the last one plotted
    double minValue_ = 0, maxValue_ = 0;
};

}  // namespace sinew::gui
