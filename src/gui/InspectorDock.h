#pragma once
// The inspector: the selected body's or muscle's name and its live values, updated with
// every state the view shows (during a run too). A muscle: its motor neuron, length and
// velocity, L_F/L_F0, the curve values afl, pfl and fv, activation, force and its moment arm
// about every unlocked DOF. A body: parent, mass, centre of mass and origin (global) and its
// DOFs' positions and velocities. While a run has borrowed the session's Simulation, a probe
// Simulation of the same Model is put in the state shown to answer.
#include <QDockWidget>
#include <QString>
#include <memory>

class QLabel;
class QTreeWidget;
class QTreeWidgetItem;

namespace sinew::dynamics {
class Simulation;
}

namespace sinew::gui {

class ModelSession;

class InspectorDock : public QDockWidget {
    Q_OBJECT
public:
    explicit InspectorDock(ModelSession* session, QWidget* parent = nullptr);
    ~InspectorDock() override;

    // The body or muscle to inspect ("" for none), as the tree and the view select it.
    void setObject(const QString& name);
    const QString& object() const { return object_; }
    QTreeWidget* table() const { return table_; }
    QLabel* title() const { return title_; }
    // The text shown for a quantity ("Force", "Moment arm about link1rz"), "" when absent.
    QString value(const QString& quantity) const;

protected:
    void showEvent(QShowEvent* event) override;

private:
    void rebuild();  // rows for the object
    void refresh();  // their values at the state shown
    const dynamics::Simulation* stateSource();
    QTreeWidgetItem* row(const QString& quantity, QTreeWidgetItem* parent = nullptr);
    void set(const QString& quantity, const QString& text);

    ModelSession* session_;
    QLabel* title_;
    QTreeWidget* table_;
    QString object_;
    int body_ = -1, muscle_ = -1;  // in the Model
    std::unique_ptr<dynamics::Simulation> probe_;
    bool probeStale_ = true;
};

}  // namespace sinew::gui
