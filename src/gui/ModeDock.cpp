#include "ModeDock.h"

#include <QAction>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QStyle>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "session/ModelSession.h"
#include "session/SimulationController.h"
#include "ViewportWidget.h"
#include "sinew/dynamics/Simulation.h"

namespace sinew::gui {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kFrameMs = 16;  // about one frame of a 60 Hz screen

QString typeDescription(analysis::ModeType t) {
    switch (t) {
        case analysis::ModeType::RBM: return ModeDock::tr("rigid-body mode (zero eigenvalue)");
        case analysis::ModeType::POM: return ModeDock::tr("pure oscillatory pair (imaginary)");
        case analysis::ModeType::SNM: return ModeDock::tr("stable non-oscillatory mode");
        case analysis::ModeType::SOM: return ModeDock::tr("stable oscillatory pair");
        case analysis::ModeType::UNM: return ModeDock::tr("unstable non-oscillatory mode");
        case analysis::ModeType::UOM: return ModeDock::tr("unstable oscillatory pair");
    }
    return {};
}

QString number(double v) { return QString::number(v, 'g', 4); }

// Equal up to rounding: a state shown again (Reset) is read back from the same numbers.
bool same(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::abs(a[i] - b[i]) > 1e-12 * std::max(1.0, std::abs(a[i]))) return false;
    return true;
}

}  // namespace

ModeDock::ModeDock(ModelSession* session, SimulationController* controller,
                   ViewportWidget* viewport, QWidget* parent)
    : QDockWidget(tr("Modes"), parent),
      session_(session),
      controller_(controller),
      viewport_(viewport) {
    setObjectName(QStringLiteral("ModeDock"));
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    layout->setContentsMargins(4, 4, 4, 4);
    caption_ = new QLabel(body);
    caption_->setObjectName(QStringLiteral("ModeCaption"));
    caption_->setWordWrap(true);
    caption_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(caption_);

    table_ = new QTableWidget(0, 6, body);
    table_->setObjectName(QStringLiteral("ModeTable"));
    table_->setHorizontalHeaderLabels({tr("Mode"), tr("Type"), tr("Re λ (1/s)"), tr("Im λ (rad/s)"),
                                       tr("Doubling / halving time (s)"), tr("Period (s)")});
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->verticalHeader()->hide();
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    layout->addWidget(table_, 1);

    auto* row = new QHBoxLayout;
    row->addWidget(new QLabel(tr("Amplitude:"), body));
    amplitude_ = new QDoubleSpinBox(body);
    amplitude_->setObjectName(QStringLiteral("ModeAmplitude"));
    amplitude_->setRange(0.1, 90);
    amplitude_->setDecimals(1);
    amplitude_->setSuffix(tr(" °"));
    amplitude_->setValue(kDefaultAmplitudeDegrees);
    amplitude_->setToolTip(
        tr("The largest DOF excursion of the animation (degrees; as a number "
           "of radians in metres when a translation moves most)"));
    row->addWidget(amplitude_);
    play_ = new QPushButton(body);
    play_->setObjectName(QStringLiteral("ModePlay"));
    play_->setEnabled(false);
    row->addWidget(play_);
    stop_ = new QPushButton(style()->standardIcon(QStyle::SP_MediaStop), tr("Stop"), body);
    stop_->setObjectName(QStringLiteral("ModeStop"));
    stop_->setToolTip(tr("Back to the analysed posture (clears the selection)"));
    stop_->setEnabled(false);
    row->addWidget(stop_);
    row->addStretch(1);
    layout->addLayout(row);
    setWidget(body);

    timer_ = new QTimer(this);
    timer_->setTimerType(Qt::PreciseTimer);
    timer_->setInterval(kFrameMs);
    connect(timer_, &QTimer::timeout, this, &ModeDock::tick);
    connect(table_, &QTableWidget::itemSelectionChanged, this, &ModeDock::selectionChanged);
    connect(amplitude_, &QDoubleSpinBox::valueChanged, this, &ModeDock::amplitudeChanged);
    connect(play_, &QPushButton::clicked, this, [this] { setPlaying(!isPlaying()); });
    connect(stop_, &QPushButton::clicked, this, &ModeDock::stop);
    // Closed (not merely behind another tab): the view shows the state again.
    connect(toggleViewAction(), &QAction::toggled, this, [this](bool on) {
        if (!on) stop();
    });
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        clear(
            tr("No stability analysis yet: Tools → Equilibrate (F6) or Tools → Stability "
               "Analysis (Shift+F6) lists the modes here."));
    });
    connect(session_, &ModelSession::documentChanged, this, [this] {
        if (hasReport_)
            clear(
                tr("The model was edited since the analysis: F6 or Shift+F6 lists its modes "
                   "again."));
    });
    connect(session_, &ModelSession::aboutToChange, this, &ModeDock::stop);
    connect(session_, &ModelSession::stateChanged, this, &ModeDock::checkStateShown);
    connect(controller_, &SimulationController::stateChanged, this, &ModeDock::checkStateShown);
    clear(
        tr("No stability analysis yet: Tools → Equilibrate (F6) or Tools → Stability "
           "Analysis (Shift+F6) lists the modes here."));
}

void ModeDock::setReport(const analysis::StabilityReport& report) {
    endAnimation();
    const QSignalBlocker block(table_);
    table_->setRowCount(0);
    table_->setEnabled(true);
    dynamics::Simulation* sim = session_->simulation();
    hasReport_ = sim != nullptr;
    if (!sim) return;
    report_ = report;
    positions_.assign(sim->dofCount(), 0);
    velocities_.assign(sim->dofCount(), 0);
    time_ = sim->time();
    for (int i = 0; i < sim->dofCount(); ++i) {
        positions_[i] = sim->position(i);
        velocities_[i] = sim->velocity(i);
    }
    dofIndex_.clear();
    for (const std::string& name : report_.dofs) dofIndex_.push_back(sim->findDof(name));
    offsets_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(report_.dofs.size()));

    const int n = static_cast<int>(report_.modes.size());
    table_->setRowCount(n);
    for (int i = 0; i < n; ++i) {
        const analysis::Mode& m = report_.modes[i];
        const QString type = QString::fromLatin1(analysis::toString(m.type));
        QString time = QStringLiteral("—"), period = QStringLiteral("—");
        if (std::isfinite(m.doublingTime))
            time = (m.doublingTime > 0 ? tr("doubling %1") : tr("halving %1"))
                       .arg(number(std::abs(m.doublingTime)));
        if (std::isfinite(m.period)) period = number(m.period);
        const QString cells[] = {QString::number(i + 1), type, number(m.re),
                                 number(m.im),           time, period};
        for (int c = 0; c < 6; ++c) {
            auto* item = new QTableWidgetItem(cells[c]);
            if (c != TypeColumn && c != TimeColumn)
                item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            item->setToolTip(typeDescription(m.type));
            table_->setItem(i, c, item);
        }
    }
    caption_->setText(
        n == 0 ? tr("The analysis found no modes (every DOF is locked).")
               : tr("%1 modes of the state at t = %2 s%3: select one to see it move.")
                     .arg(n)
                     .arg(sim->time(), 0, 'f', 3)
                     .arg(report_.atEquilibrium ? QString() : tr(" (not an equilibrium)")));
    checkStateShown();
}

void ModeDock::clear(const QString& why) {
    endAnimation();
    hasReport_ = false;
    report_ = {};
    positions_.clear();
    velocities_.clear();
    dofIndex_.clear();
    {
        const QSignalBlocker block(table_);
        table_->setRowCount(0);
    }
    table_->setEnabled(true);
    caption_->setText(why);
}

bool ModeDock::isPlaying() const { return timer_->isActive(); }

double ModeDock::animationTime() const {
    return base_ + (isPlaying() ? static_cast<double>(clock_.nsecsElapsed()) * 1e-9 : 0.0);
}

double ModeDock::phaseAt(double t) const {
    if (shown_ < 0) return 0;
    if (motion_.oscillatory) return report_.modes[shown_].im * t;
    return std::sin(2 * kPi * t / kRealSweepPeriod);
}

void ModeDock::seek(double t) {
    if (shown_ < 0) return;
    base_ = t;
    if (isPlaying()) clock_.restart();
    showPoseAt(t, isPlaying());
}

void ModeDock::setPlaying(bool on) {
    if (shown_ < 0) on = false;
    if (on && !isPlaying()) {
        clock_.restart();
        timer_->start();
        showPoseAt(base_, true);
    } else if (!on && isPlaying()) {
        base_ = animationTime();
        timer_->stop();
        showPoseAt(base_, false);  // held: drawn at full quality
    }
    play_->setText(isPlaying() ? tr("Pause") : tr("Play"));
    play_->setIcon(
        style()->standardIcon(isPlaying() ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
}

void ModeDock::stop() {
    table_->clearSelection();  // selectionChanged ends the animation
    endAnimation();
}

void ModeDock::selectionChanged() {
    const QList<QTableWidgetItem*> items = table_->selectedItems();
    const int row = items.isEmpty() ? -1 : items.first()->row();
    endAnimation();
    if (row < 0 || !hasReport_) {
        if (hasReport_ && table_->isEnabled())
            caption_->setText(tr("Select a mode to see it move."));
        return;
    }
    std::string error;
    if (!analysis::modeMotion(report_, row, amplitude_->value() * kPi / 180, motion_, &error)) {
        caption_->setText(QString::fromStdString(analysis::describeMode(report_, row)) + "\n" +
                          tr("It cannot be shown: %1.").arg(QString::fromStdString(error)));
        return;
    }
    shown_ = row;
    base_ = 0;
    caption_->setText(QString::fromStdString(analysis::describeMode(report_, row)));
    play_->setEnabled(true);
    stop_->setEnabled(true);
    setPlaying(true);
}

void ModeDock::amplitudeChanged() {
    if (shown_ < 0) return;
    std::string error;
    if (analysis::modeMotion(report_, shown_, amplitude_->value() * kPi / 180, motion_, &error))
        showPoseAt(animationTime(), isPlaying());
}

void ModeDock::tick() { showPoseAt(animationTime(), true); }

void ModeDock::showPoseAt(double t, bool moving) {
    dynamics::Simulation* sim = session_->simulation();
    if (shown_ < 0 || !sim || !atAnalysedState()) {
        stop();
        return;
    }
    offsets_ = motion_.offsets(phaseAt(t));
    // The Simulation at the pose for one snapshot, then back: nothing else sees it.
    for (std::size_t k = 0; k < dofIndex_.size(); ++k)
        if (dofIndex_[k] >= 0)
            sim->setPosition(dofIndex_[k], positions_[dofIndex_[k]] + offsets_[k]);
    const dynamics::Snapshot pose = sim->snapshot();
    for (int d : dofIndex_)
        if (d >= 0) sim->setPosition(d, positions_[d]);
    viewport_->showPose(pose, moving);
}

void ModeDock::endAnimation() {
    timer_->stop();
    shown_ = -1;
    base_ = 0;
    offsets_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(report_.dofs.size()));
    viewport_->clearPose();
    play_->setEnabled(false);
    stop_->setEnabled(false);
    play_->setText(tr("Play"));
    play_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
}

bool ModeDock::atAnalysedState() const {
    if (!hasReport_ || session_->simulationBorrowed() || !session_->simulation()) return false;
    return same({session_->time()}, {time_}) && same(session_->positions(), positions_) &&
           same(session_->velocities(), velocities_);
}

void ModeDock::checkStateShown() {
    if (!hasReport_) return;
    const bool here = atAnalysedState();
    if (here == table_->isEnabled()) return;
    table_->setEnabled(here);
    if (!here) {
        stop();
        caption_->setText(
            tr("The state shown is not the one these modes are of: Reset "
               "(Ctrl+R) or the timeline shows it again; Shift+F6 analyses the "
               "state shown."));
    } else {
        caption_->setText(tr("Select a mode to see it move."));
    }
}

}  // namespace sinew::gui
