#pragma once
// Tools -> Stability Atlas: the stability atlas of one or two unlocked DOFs in a dock. The
// sweep settings (a DOF, from, to and N per axis: degrees for rotations, m for
// translations), Compute (Stop while it runs), a progress bar, and the heat map of the
// rightmost eigenvalue (render::atlasHeatMap, the picture `sinew atlas --png` writes) filled
// in as the postures finish. The atlas is computed on a worker thread of its own (with the
// atlas's own threads) from a copy of the Model, so the window stays responsive and edits
// meanwhile do not disturb it. Hovering a cell says what was found there; clicking a
// computed one asks for that posture and F6 (postureChosen), which the main window makes one
// undo step.
#include <QDockWidget>
#include <QImage>
#include <QStringList>
#include <atomic>
#include <cstddef>
#include <memory>
#include <thread>

#include "sinew/analysis/StabilityAtlas.h"
#include "sinew/render/AtlasHeatMap.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;

namespace sinew::gui {

class ModelSession;

class AtlasDock : public QDockWidget {
    Q_OBJECT
public:
    explicit AtlasDock(ModelSession* session, QWidget* parent = nullptr);
    // Stops the worker and waits for it (a posture being computed finishes first).
    ~AtlasDock() override;

    // The sweep settings of axis 0 (the heat map's x with one axis, its y with two) and
    // axis 1 (whose DOF box starts with "(none)": one axis).
    QComboBox* dofBox(int axis) const { return axes_[axis].dof; }
    QDoubleSpinBox* fromBox(int axis) const { return axes_[axis].from; }
    QDoubleSpinBox* toBox(int axis) const { return axes_[axis].to; }
    QSpinBox* countBox(int axis) const { return axes_[axis].count; }
    QPushButton* computeButton() const { return compute_; }
    QProgressBar* progressBar() const { return progress_; }
    QWidget* heatMapView() const { return view_; }
    // What the mouse is over (or the last message): posture, f, max Re(lambda), unstable
    // modes, or why the posture is infeasible.
    QLabel* cellLabel() const { return cellLabel_; }
    // The line under Compute: what is being computed, or what was (postures, seconds,
    // threads, "(stopped)", equilibrated, stable), or why nothing was.
    QString summary() const;

    // The axes the settings give; false with *error when they do not make a sweep (no DOF,
    // the same DOF twice).
    bool sweepAxes(std::vector<analysis::AtlasAxis>& axes, QString* error = nullptr) const;
    // Starts the atlas with the settings shown, of the Model as the Document gives it (the
    // other DOFs where the file has them). False (with *error) when no model is open, it is
    // already computing, or the settings do not make a sweep.
    bool compute(QString* error = nullptr);
    // Asks the worker to stop; finished() follows once the postures begun are done.
    void stop();
    bool isComputing() const { return worker_ != nullptr; }

    // The table as far as it is computed (points not reached yet are !computed), and the
    // heat map drawn from it.
    const analysis::StabilityAtlas& atlas() const { return atlas_; }
    const render::AtlasHeatMap& heatMap() const { return heat_; }
    // The picture the view shows (device pixels), and where atlas point `index` is drawn in
    // it ((-1, -1) when it is not on the picture).
    const QImage& picture() const { return picture_; }
    QPointF cellCentre(std::size_t index) const;
    // The text the hover shows for atlas point `index`.
    QString describe(std::size_t index) const;
    // The DOF settings of atlas point `index` ("link1rz=0.3490658503988659", radians), and
    // the undo step's name ("Atlas Posture link1rz = 20°").
    QStringList settingsOf(std::size_t index) const;
    QString postureLabel(std::size_t index) const;

signals:
    void pointFinished(std::size_t index);
    // The worker ended: all done, stopped, or refused (atlas().error).
    void finished();
    // A computed cell was clicked: set these DOFs and equilibrate, as one undo step.
    void postureChosen(const QStringList& settings, const QString& label);

private:
    struct Axis {
        QComboBox* dof = nullptr;
        QDoubleSpinBox* from = nullptr;
        QDoubleSpinBox* to = nullptr;
        QSpinBox* count = nullptr;
        int unit = -1;  // what the boxes hold: 1 degrees, 0 m, -1 not set yet
    };
    class View;
    struct Worker {
        std::thread thread;
        std::atomic<bool> stop{false};
    };
    void refreshDofs();
    void dofChosen(int axis);
    void updateEnabled();
    void pointArrived(quint64 run, std::size_t index, const analysis::AtlasPoint& point);
    void runEnded(quint64 run, const std::shared_ptr<analysis::StabilityAtlas>& result);
    void stopAndWait();
    void clearAtlas();
    void redraw();
    long pointAt(const QPointF& pos) const;  // the atlas point under a view position, or -1
    void hovered(const QPointF& pos);
    void clicked(const QPointF& pos);
    bool isRotation(const std::string& dof) const;

    ModelSession* session_;
    Axis axes_[2];
    QPushButton* compute_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QWidget* view_ = nullptr;  // a View
    QLabel* cellLabel_ = nullptr;
    QLabel* summary_ = nullptr;
    QTimer* redrawTimer_ = nullptr;

    std::unique_ptr<Worker> worker_;
    quint64 run_ = 0;  // the run whose reports count; earlier ones' late reports are dropped
    std::shared_ptr<const model::Model> model_;  // the Model the atlas is of
    analysis::StabilityAtlas atlas_;
    std::size_t done_ = 0;
    render::AtlasHeatMap heat_;
    render::HeatMapLayout layout_;
    QImage picture_;
};

}  // namespace sinew::gui
