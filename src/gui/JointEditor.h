#pragma once
// Edit -> Degrees of Freedom: per DOF a slider and a spin box (degrees for rotations, model
// units for translations) and a lock check box; zero all; store and recall named postures
// (the body file's Posture elements). Locked DOFs are listed on request (Show locked). Every
// change is an undoable edit of the DOF's State or
// Locked element; while a simulation runs the sliders follow it.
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

    // Puts the keyboard focus in the first unlocked DOF's spin box, its text selected.
    void focusFirstDof();
    void zeroAll();
    bool storePosture(const QString& name);
    bool recallPosture(const QString& name);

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
    bool updating_ = false;
    int drag_ = 0;  // numbers slider drags: one drag is one undo step
};

}  // namespace sinew::gui
