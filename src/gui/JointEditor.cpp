#include "JointEditor.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "session/ModelSession.h"
#include "sinew/model/DocumentEdits.h"

namespace sinew::gui {

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;
// Slider ticks per display unit: 0.1 degree, or 1 mm for a translation in metres.
constexpr double kRotationTicks = 10, kTranslationTicks = 1000;
constexpr int kFine = 10;  // Shift+drag moves the slider this many times slower

// A slider that Shift+drag moves kFine times slower than the mouse, for fine angles.
class FineSlider : public QSlider {
public:
    using QSlider::QSlider;

protected:
    void mousePressEvent(QMouseEvent* e) override {
        if (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier)) {
            fine_ = true;
            pressX_ = e->position().x();
            pressValue_ = value();
            setSliderDown(true);
            e->accept();
            return;
        }
        QSlider::mousePressEvent(e);
    }
    void mouseMoveEvent(QMouseEvent* e) override {
        if (!fine_) return QSlider::mouseMoveEvent(e);
        const double ticksPerPixel =
            static_cast<double>(maximum() - minimum()) / std::max(1, width());
        setValue(pressValue_ + static_cast<int>(std::lround((e->position().x() - pressX_) *
                                                            ticksPerPixel / kFine)));
        e->accept();
    }
    void mouseReleaseEvent(QMouseEvent* e) override {
        if (!fine_) return QSlider::mouseReleaseEvent(e);
        fine_ = false;
        setSliderDown(false);
        e->accept();
    }

private:
    bool fine_ = false;
    double pressX_ = 0;
    int pressValue_ = 0;
};

}  // namespace

JointEditor::JointEditor(ModelSession* session, QWidget* parent)
    : QDockWidget(tr("Degrees of Freedom"), parent), session_(session) {
    setObjectName(QStringLiteral("JointEditor"));
    auto* box = new QWidget(this);
    auto* layout = new QVBoxLayout(box);
    layout->setContentsMargins(4, 4, 4, 4);

    auto* scroll = new QScrollArea(box);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    rowsBox_ = new QWidget(scroll);
    auto* rowsLayout = new QVBoxLayout(rowsBox_);
    rowsLayout->setContentsMargins(0, 0, 0, 0);
    grid_ = new QGridLayout;
    rowsLayout->addLayout(grid_);
    // Under the sliders, in the scrolled part: the dock needs no more room than before.
    live_ = new QCheckBox(tr("Equilibrate while dragging"), rowsBox_);
    live_->setObjectName(QStringLiteral("EquilibrateWhileDragging"));
    live_->setToolTip(
        tr("Equilibrate (F6) and analyse the stability at every posture set here, "
           "in the background; the status bar shows the result, and one drag "
           "stays one undo step"));
    rowsLayout->addWidget(live_);
    rowsLayout->addStretch(1);
    grid_->setColumnStretch(1, 1);
    scroll->setWidget(rowsBox_);
    layout->addWidget(scroll, 1);

    auto* buttons = new QHBoxLayout;
    zeroAll_ = new QPushButton(tr("Zero All"), box);
    zeroAll_->setToolTip(tr("Set every unlocked degree of freedom to 0 (and its velocity to 0)"));
    buttons->addWidget(zeroAll_);
    buttons->addStretch(1);
    showLocked_ = new QCheckBox(tr("Show locked"), box);
    showLocked_->setObjectName(QStringLiteral("ShowLockedDofs"));
    showLocked_->setToolTip(tr("Also list the locked degrees of freedom (held at their State)"));
    buttons->addWidget(showLocked_);
    layout->addLayout(buttons);

    auto* postureRow = new QHBoxLayout;
    postureRow->addWidget(new QLabel(tr("Posture:"), box));
    postures_ = new QComboBox(box);
    postures_->setEditable(true);
    postures_->setInsertPolicy(QComboBox::NoInsert);
    postures_->setToolTip(tr("A named posture: pick one to recall, or type a new name to store"));
    postures_->setMinimumContentsLength(5);  // narrow docks stay possible
    postures_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    postureRow->addWidget(postures_, 1);
    store_ = new QPushButton(tr("Store"), box);
    store_->setToolTip(tr("Store the positions shown as this posture in every DOF (Posture elements)"));
    recall_ = new QPushButton(tr("Recall"), box);
    recall_->setToolTip(tr("Set every DOF to this posture"));
    postureRow->addWidget(store_);
    postureRow->addWidget(recall_);
    layout->addLayout(postureRow);
    setWidget(box);

    connect(zeroAll_, &QPushButton::clicked, this, &JointEditor::zeroAll);
    connect(showLocked_, &QCheckBox::toggled, this, &JointEditor::refresh);
    connect(store_, &QPushButton::clicked, this, [this] { storePosture(postures_->currentText()); });
    connect(recall_, &QPushButton::clicked, this, [this] { recallPosture(postures_->currentText()); });
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        postures_->setCurrentText({});  // another file: the last one's posture name does not apply
        rebuildRows();
    });
    connect(session_, &ModelSession::documentChanged, this, [this](bool structural) {
        if (structural) refreshPostures();
        refresh();
    });
    connect(session_, &ModelSession::stateChanged, this, &JointEditor::refresh);
    rebuildRows();
}

int JointEditor::findDof(const QString& name) const {
    for (int i = 0; i < dofCount(); ++i)
        if (rows_[i].name.compare(name, Qt::CaseInsensitive) == 0) return i;
    return -1;
}

void JointEditor::rebuildRows() {
    for (Row& r : rows_) {
        delete r.label;
        delete r.slider;
        delete r.spin;
        delete r.lock;
    }
    rows_.clear();
    const model::Model* m = session_->model();
    if (m) {
        for (const auto& ref : m->dofOrder()) {
            const model::DegreeOfFreedom& d = m->dof(ref);
            Row r;
            r.name = QString::fromStdString(d.name);
            r.rotation = d.type == model::DofType::Rotation;
            r.label = new QLabel(r.name, rowsBox_);
            r.label->setToolTip(tr("%1 of %2").arg(r.rotation ? tr("Rotation") : tr("Translation"),
                                                   QString::fromStdString(m->bodies[ref.body].name)));
            r.slider = new FineSlider(Qt::Horizontal, rowsBox_);
            r.slider->setMinimumWidth(90);
            r.slider->setObjectName(r.name + QStringLiteral("Slider"));
            r.spin = new QDoubleSpinBox(rowsBox_);
            r.spin->setObjectName(r.name + QStringLiteral("SpinBox"));
            r.spin->setKeyboardTracking(false);
            if (r.rotation) {
                // The slider shows the angle within one turn (a fall can wind a joint round
                // many times; the spin box shows the whole angle) and moves it from there.
                r.slider->setRange(static_cast<int>(-180 * kRotationTicks),
                                   static_cast<int>(180 * kRotationTicks));
                r.slider->setPageStep(static_cast<int>(10 * kRotationTicks));
                r.slider->setToolTip(
                    tr("The angle within one turn; drag to turn the joint (Shift+drag: %1 times "
                       "finer), or use the arrow keys (0.1°) and Page Up/Down (10°)")
                        .arg(kFine));
                r.spin->setRange(-99999.99, 99999.99);
                r.spin->setDecimals(2);
                r.spin->setSuffix(QStringLiteral("°"));
            } else {
                r.slider->setRange(static_cast<int>(-1 * kTranslationTicks),
                                   static_cast<int>(1 * kTranslationTicks));
                r.spin->setRange(-1e6, 1e6);
                r.spin->setDecimals(4);
                r.spin->setSingleStep(0.01);
            }
            r.lock = new QCheckBox(tr("Locked"), rowsBox_);
            r.lock->setObjectName(r.name + QStringLiteral("Locked"));
            const int row = static_cast<int>(rows_.size());
            grid_->addWidget(r.label, row, 0);
            grid_->addWidget(r.slider, row, 1);
            grid_->addWidget(r.spin, row, 2);
            grid_->addWidget(r.lock, row, 3);
            connect(r.slider, &QSlider::valueChanged, this, [this, row](int v) {
                // A drag is one undo step: its edits merge while the slider is held. The
                // slider moves the value by as much as itself (a rotation's slider shows it
                // within one turn).
                Row& rr = rows_[row];
                const double ticks = rr.rotation ? kRotationTicks : kTranslationTicks;
                const double moved = (v - rr.sliderShown) / ticks;
                rr.sliderShown = v;
                if (updating_) return;
                if (rr.slider->isSliderDown()) emit sliderDragged();
                const std::vector<double>& q = session_->positions();
                const double now = row < static_cast<int>(q.size())
                                       ? q[row] / (rr.rotation ? kDegree : 1.0)
                                       : rr.spin->value();
                setPosition(row, now + moved, rr.slider->isSliderDown());
            });
            connect(r.slider, &QSlider::sliderPressed, this, [this] { ++drag_; });
            connect(r.spin, &QDoubleSpinBox::valueChanged, this, [this, row](double v) {
                if (!updating_) setPosition(row, v, false);
            });
            connect(r.lock, &QCheckBox::toggled, this, [this, row](bool on) {
                if (!updating_) setLocked(row, on);
            });
            rows_.push_back(r);
        }
    }
    zeroAll_->setEnabled(m != nullptr);
    store_->setEnabled(m != nullptr);
    recall_->setEnabled(m != nullptr);
    refreshPostures();
    refresh();
}

void JointEditor::refreshPostures() {
    const QString current = postures_->currentText();
    postures_->clear();
    if (const model::Model* m = session_->model()) {
        QStringList names;
        for (const auto& b : m->bodies)
            for (const auto& d : b.dofs)
                for (const auto& p : d.postures) {
                    const QString n = QString::fromStdString(p.name);
                    if (!n.isEmpty() && !names.contains(n, Qt::CaseInsensitive)) names << n;
                }
        postures_->addItems(names);
    }
    postures_->setCurrentText(current);
}

void JointEditor::refresh() {
    const model::Model* m = session_->model();
    if (!m) return;
    const auto order = m->dofOrder();
    if (order.size() != rows_.size()) {
        rebuildRows();
        return;
    }
    const std::vector<double>& q = session_->positions();
    updating_ = true;
    for (std::size_t i = 0; i < rows_.size(); ++i) {
        Row& r = rows_[i];
        const model::DegreeOfFreedom& d = m->dof(order[i]);
        const double value = i < q.size() ? q[i] : d.position;
        const double display = r.rotation ? value / kDegree : value;
        r.spin->setValue(display);
        if (r.rotation) {
            r.slider->setValue(
                static_cast<int>(std::lround(std::remainder(display, 360.0) * kRotationTicks)));
        } else {  // a translation beyond the slider's range widens it
            const int reach = static_cast<int>(std::ceil(std::max(1.0, std::abs(display) * 1.25)) *
                                               kTranslationTicks);
            if (reach > r.slider->maximum()) r.slider->setRange(-reach, reach);
            r.slider->setValue(static_cast<int>(std::lround(display * kTranslationTicks)));
        }
        r.sliderShown = r.slider->value();
        r.lock->setChecked(d.locked);
        if (!d.locked) r.keep = false;
        const bool visible = showLocked_->isChecked() || !d.locked || r.keep;
        for (QWidget* w : {static_cast<QWidget*>(r.label), static_cast<QWidget*>(r.slider),
                           static_cast<QWidget*>(r.spin), static_cast<QWidget*>(r.lock)})
            w->setVisible(visible);
    }
    updating_ = false;
}

void JointEditor::setPosition(int row, double displayValue, bool merge) {
    const model::Model* m = session_->model();
    if (!m || row < 0 || row >= dofCount()) return;
    const Row& r = rows_[row];
    const auto ref = m->findDof(r.name.toStdString());
    if (!ref) return;
    const double value = r.rotation ? displayValue * kDegree : displayValue;
    const double velocity = m->dof(*ref).velocity;
    const std::string name = r.name.toStdString();
    // Every posture edit has a merge key, so that live equilibration can merge its result
    // into the edit's own undo step; only a drag's steps share theirs.
    const QString key = merge ? QStringLiteral("drag:%1:%2").arg(r.name).arg(drag_)
                              : QStringLiteral("set:%1:%2").arg(r.name).arg(++edit_);
    const bool ok = session_->applyEdit(
        tr("Set %1").arg(r.name),
        [name, value, velocity](io::Document& doc) {
            return model::setDofState(doc, name, value, velocity);
        },
        nullptr, key);
    refresh();  // shows the Document's value (also when the edit was refused)
    if (ok) emit postureEdited(key);
}

void JointEditor::setLocked(int row, bool locked) {
    rows_[row].keep = locked;
    const std::string name = rows_[row].name.toStdString();
    session_->applyEdit((locked ? tr("Lock %1") : tr("Unlock %1")).arg(rows_[row].name),
                        [name, locked](io::Document& doc) {
                            return model::setDofLocked(doc, name, locked);
                        });
    refresh();
}

void JointEditor::focusFirstDof() {
    for (const Row& r : rows_)
        if (r.spin->isVisibleTo(this) && r.spin->isEnabled()) {
            r.spin->setFocus(Qt::ShortcutFocusReason);
            r.spin->selectAll();
            return;
        }
}

void JointEditor::zeroAll() {
    const model::Model* m = session_->model();
    if (!m) return;
    std::vector<model::DofValue> zero;
    for (const auto& ref : m->dofOrder())
        if (!m->dof(ref).locked) zero.push_back({m->dof(ref).name, 0, 0});
    const QString key = QStringLiteral("zero:%1").arg(++edit_);
    const bool ok = session_->applyEdit(
        tr("Zero All Joint Angles"),
        [zero](io::Document& doc) { return model::setDofStates(doc, zero); }, nullptr, key);
    refresh();
    if (ok) emit postureEdited(key);
}

bool JointEditor::storePosture(const QString& name) {
    const model::Model* m = session_->model();
    const QString trimmed = name.trimmed();
    if (!m || trimmed.isEmpty()) return false;
    std::vector<model::DofValue> values;
    const std::vector<double>& q = session_->positions();
    const auto order = m->dofOrder();
    for (std::size_t i = 0; i < order.size(); ++i)
        values.push_back({m->dof(order[i]).name, i < q.size() ? q[i] : m->dof(order[i]).position, 0});
    const std::string n = trimmed.toStdString();
    const bool ok = session_->applyEdit(tr("Store Posture %1").arg(trimmed),
                                        [n, values](io::Document& doc) {
                                            return model::storePosture(doc, n, values);
                                        });
    refreshPostures();
    postures_->setCurrentText(trimmed);
    return ok;
}

bool JointEditor::recallPosture(const QString& name) {
    const model::Model* m = session_->model();
    const std::string wanted = name.trimmed().toStdString();
    if (!m || wanted.empty()) return false;
    std::vector<model::DofValue> values;
    for (const auto& b : m->bodies)
        for (const auto& d : b.dofs)
            for (const auto& p : d.postures)
                if (io::equalsIgnoreCase(p.name, wanted)) {
                    values.push_back({d.name, p.position, p.velocity});
                    break;
                }
    if (values.empty()) return false;
    const QString key = QStringLiteral("recall:%1").arg(++edit_);
    const bool ok = session_->applyEdit(
        tr("Recall Posture %1").arg(name.trimmed()),
        [values](io::Document& doc) { return model::setDofStates(doc, values); }, nullptr, key);
    refresh();
    if (ok) emit postureEdited(key);
    return ok;
}

}  // namespace sinew::gui
