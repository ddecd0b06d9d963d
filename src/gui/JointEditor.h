#pragma once
// Edit -> Degrees of Freedom: per DOF a slider and a spin box (degrees for rotations, model
// units for translations) and a lock check box; zero all; store and recall named postures
// (the body file's Posture elements). Locked DOFs are listed on request (Show locked). Every
// change is an undoable edit of the DOF's State or
// Locked element; while a simulation runs the sliders follow it. With *Equilibrate while
// dragging* ticked every posture edit is announced (postureEdited) for LiveEquilibrator.
#include <QDockWidget>
#include <QString>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGridLayout;
class QPushButton;
class QSlider;
class QLabel;

namespace sinew::gui {

class ModelSession;

class JointEditor : public QDockWidget {
    Q_OBJECT
public:
    explicit JointEditor(ModelSession* session, QWidget* parent = nullptr);

    int dofCount() const { return static_cast<int>(rows_.size()); }
    int findDof(const QString& name) const;
    QSlider* slider(int dof) const { return rows_[dof].slider; }
    QDoubleSpinBox* spinBox(int dof) const { return rows_[dof].spin; }
    QCheckBox* lockBox(int dof) const { return rows_[dof].lock; }
    QPushButton* zeroAllButton() const { return zeroAll_; }
    QCheckBox* showLockedBox() const { return showLocked_; }
    QComboBox* postureBox() const { return postures_; }
    QPushButton* storeButton() const { return store_; }
    QPushButton* recallButton() const { return recall_; }
    // "Equilibrate while dragging": the window connects it to its LiveEquilibrator.
    QCheckBox* liveEquilibrationBox() const { return live_; }

    // Puts the keyboard focus in the first unlocked DOF's spin box, its text selected.
    void focusFirstDof();
    void zeroAll();
    bool storePosture(const QString& name);
    bool recallPosture(const QString& name);

signals:
    // A posture edit (slider, spin box, Zero All, Recall) was made and is the top undo step,
    // which `mergeKey` names: a drag's steps share their key, other edits get one of their own.
    void postureEdited(const QString& mergeKey);
    // A slider is being dragged (sent before each of the drag's edits): the 3-D view draws
    // fast frames meanwhile.
    void sliderDragged();

private:
    struct Row {
        QString name;
        bool rotation = true;
        QLabel* label = nullptr;
        QSlider* slider = nullptr;
        QDoubleSpinBox* spin = nullptr;
        QCheckBox* lock = nullptr;
        bool keep = false;  // locked here: stays visible while locked DOFs are hidden
        int sliderShown = 0;  // the slider's value as last set or seen (moves are relative)
    };
    void rebuildRows();
    void refresh();
    void refreshPostures();
    void setPosition(int row, double displayValue, bool merge);
    void setLocked(int row, bool locked);

    ModelSession* session_;
    QWidget* rowsBox_;
    QGridLayout* grid_;
    std::vector<Row> rows_;
    QPushButton* zeroAll_;
    QCheckBox* showLocked_;
    QComboBox* postures_;
    QPushButton* store_;
    QPushButton* recall_;
    QCheckBox* live_;
    bool updating_ = false;
    int drag_ = 0;  // numbers slider drags: one drag is one undo step
    int edit_ = 0;  // numbers the other posture edits (their own merge keys)
};

}  // namespace sinew::gui
