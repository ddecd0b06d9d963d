#pragma once
// The equilibration editor: the EquilibrationType drop-down and, per motor neuron, its
// EqCCost, EqBounds and (for UserDefined) EqQCost, all editable (undoable Document edits),
// plus the neuron's current output; and the Equilibrate button (Tools -> Equilibrate, F6).
// On a second page, the feedback table: one row per feedback synapse (<Synapse
// Type="treevalue">) with its neuron, source (drop-downs), gain and delay, all editable,
// and Add and Remove beside the pages' tabs.
// Editing a cell while several cells of the same column are selected sets them all.
#include <QDockWidget>
#include <QList>
#include <vector>

class QComboBox;
class QPushButton;
class QTabWidget;
class QToolButton;
class QTableWidget;
class QTableWidgetItem;

namespace sinew::gui {

class ModelSession;

class EquilibrationEditor : public QDockWidget {
    Q_OBJECT
public:
    enum Column { NeuronColumn, MuscleColumn, CCostColumn, LowerColumn, UpperColumn, QCostColumn,
                  ActivationColumn, ColumnCount };

    enum FeedbackColumn {
        FeedbackNeuronColumn,
        SourceColumn,
        GainColumn,
        DelayColumn,
        FeedbackColumnCount
    };

    explicit EquilibrationEditor(ModelSession* session, QWidget* parent = nullptr);

    QComboBox* typeBox() const { return type_; }
    QTableWidget* table() const { return table_; }
    QPushButton* equilibrateButton() const { return equilibrate_; }
    int findNeuron(const QString& name) const;

    // Sets a cell's value as typing it would (for every selected row of that column when
    // `row` is among them). False when refused.
    bool setValue(int row, Column column, double value);

    QTableWidget* feedbackTable() const { return feedback_; }
    QToolButton* addFeedbackButton() const { return addFeedback_; }
    QToolButton* removeFeedbackButton() const { return removeFeedback_; }
    // The Neurons and Feedback pages.
    QTabWidget* tabs() const { return tabs_; }
    // The row of a neuron's index-th feedback synapse, -1 when none.
    int findFeedback(const QString& neuron, int index = 0) const;
    // Sets a feedback cell as choosing or typing it would (every selected row of that column
    // when `row` is among them): a neuron's name (the synapse moves to it), a source's path,
    // or a number. False when refused (said).
    bool setFeedback(int row, FeedbackColumn column, const QString& text);
    // A feedback synapse of gain 0 and delay 0.05 s from the first unlocked DOF's position, onto
    // `neuron` (empty: the current row's neuron, else the first neuron).
    bool addFeedback(const QString& neuron = {});
    // Removes the feedback synapses of these rows (empty: the selected ones), one undo step.
    bool removeFeedback(QList<int> rows = {});

signals:
    void equilibrateRequested();

private:
    void rebuild();
    void refresh();
    void itemChanged(QTableWidgetItem* item);
    void typeChosen(int index);
    void refreshFeedback();
    void feedbackChanged(QTableWidgetItem* item);

    ModelSession* session_;
    QComboBox* type_;
    QTableWidget* table_;
    QPushButton* equilibrate_;
    QTableWidget* feedback_;
    QTabWidget* tabs_;
    QToolButton* addFeedback_;
    QToolButton* removeFeedback_;
    struct FeedbackRow {
        int neuron = -1, index = -1;  // model::Neuron::feedback[index] of Model::neurons[neuron]
    };
    std::vector<FeedbackRow> feedbackRows_;
    bool updating_ = false;
};

}  // namespace sinew::gui
