#pragma once
// Building the model in the window: Add -> Body, Degree of Freedom, Muscle, Path Point,
// Neuron, Feedback Synapse, Perturbation; Edit -> Delete; a perturbation's shapes and their
// rows (a table, ShapeRowsDialog); the same in the model tree's context menu. A muscle
// comes with its motor neuron and the file's curves (or the tutorial's), and its path points are
// placed by clicking on bodies in the 3-D view; the selected muscle's points are dragged there.
// Every change is one of model/DocumentEdits' named edits through ModelSession::applyEdit:
// one undo step, refused with the compiler's (or the edit's) message when it would not do.
#include <Eigen/Core>
#include <QObject>
#include <QString>
#include <optional>
#include <vector>

#include "sinew/model/DocumentEdits.h"

class QAction;
class QMenu;
class QModelIndex;
class QPoint;
class QWidget;

namespace tinyxml2 {
class XMLElement;
}

namespace sinew::gui {

class ModelSession;
class ModelTreeDock;
class ViewportWidget;

class ModelBuilder : public QObject {
    Q_OBJECT
public:
    ModelBuilder(ModelSession* session, ModelTreeDock* tree, ViewportWidget* view, QWidget* window);

    // The Add menu's actions and Edit -> Delete, created here (children of `window`).
    QList<QAction*> addActions() const { return adds_; }
    QAction* deleteAction() const { return delete_; }

    // The edits, without dialogs (what the dialogs end in). False when refused (said).
    bool addBody(const model::BodySpec& body, const std::optional<model::DofSpec>& dof);
    bool addDof(const QString& body, const model::DofSpec& dof);
    bool addNeuron(const model::NeuronSpec& neuron);
    bool addMuscle(const model::MuscleSpec& muscle);
    // A feedback synapse (<Synapse Type="treevalue">) of a neuron.
    bool addFeedbackSynapse(const QString& neuron, const model::FeedbackSynapseSpec& synapse);
    // A perturbation (<Environment><Perturbations>), selected in the tree once added.
    bool addPerturbation(const model::PerturbationSpec& perturbation);
    // The rows of a perturbation's index-th shape; one more shape (a copy of its last).
    bool setShapeRows(const QString& perturbation, int index,
                      const std::vector<model::ShapeRow>& rows);
    bool addShape(const QString& perturbation);
    bool setEqWrench(const QString& perturbation, const model::Vector3& wrench);
    // Removes an element of the live Document (refused, with what refers to it, when
    // anything does).
    bool remove(const tinyxml2::XMLElement* element);
    // A path point of `muscle` moved to a global position (kept on its body): one undo
    // step per `drag`.
    bool movePathPoint(const QString& muscle, int index, const Eigen::Vector3d& global, int drag);

    // Click placement in the view: a new muscle's points (Enter adds it, with two or more),
    // or one more point of an existing muscle (put where it lengthens the path least).
    void startMuscle(const model::MuscleSpec& muscle);
    void startPathPoint(const QString& muscle);
    void cancelPlacement();
    bool isPlacing() const { return mode_ != Mode::None; }
    const model::MuscleSpec& pendingMuscle() const { return pending_; }

    // The tree's context menu for a source-model index (what can be added or deleted there).
    QMenu* contextMenu(const QModelIndex& sourceIndex, QWidget* parent);

    // A global point in a body's frame at the state shown ("ground": the world).
    std::optional<model::Vector3> toBody(const QString& body, const Eigen::Vector3d& global) const;
    // Where a new point goes in a path (global points) so that it adds the least length:
    // the index it is inserted before (the path's size: at the end).
    static int bestInsertion(const std::vector<Eigen::Vector3d>& path,
                             const Eigen::Vector3d& point);

public slots:
    void addBodyDialog();
    void addDofDialog();
    void addMuscleDialog();
    void addPathPointToSelected();
    void addNeuronDialog();
    // Neuron (the selected one, else the first), source, gain and delay.
    void addFeedbackSynapseDialog();
    // Name, type, frame, direction, point (or the DOF moved), shape and its first row.
    void addPerturbationDialog();
    // The table of a perturbation shape's rows (a <ShapeParameters> of the live Document).
    void editShapeRowsDialog(const tinyxml2::XMLElement* shape);
    void deleteSelected();

private:
    enum class Mode { None, Muscle, PathPoint };
    bool apply(const QString& label, const std::function<bool(io::Document&, std::string*)>& edit,
               const QString& mergeKey = {});
    void pointPlaced(const QString& body, const Eigen::Vector3d& global);
    void placementKey(int key);
    void updatePrompt();
    void updateActions();
    QString selectedBody() const;    // the body the tree's selection is in, "" for none
    QString selectedMuscle() const;  // likewise for a muscle
    const tinyxml2::XMLElement* selectedElement() const;
    bool deletable(const tinyxml2::XMLElement* e) const;

    ModelSession* session_;
    ModelTreeDock* tree_;
    ViewportWidget* view_;
    QWidget* window_;
    QList<QAction*> adds_;
    QAction* addPathPoint_;
    QAction* addFeedback_;
    QAction* addPerturbation_;
    QAction* delete_;
    Mode mode_ = Mode::None;
    model::MuscleSpec pending_;            // the muscle being placed
    std::vector<Eigen::Vector3d> placed_;  // its points, global
    QString target_;                       // the muscle a point is added to
};

}  // namespace sinew::gui
