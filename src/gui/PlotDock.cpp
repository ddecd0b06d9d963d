#include "PlotDock.h"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QImage>
#include <QLabel>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QListWidget>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QPen>
#include <QPixmap>
#include <QPushButton>
#include <QSaveFile>
#include <QTimer>
#include <QScatterSeries>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "session/ModelSession.h"
#include "session/SimulationController.h"
#include "sinew/io/Document.h"

namespace sinew::gui {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Kelly's colours of maximum contrast (white and black left out): sixteen curves that can
// all be told apart.
const QColor kPalette[PlotDock::kMaxCurves] = {
    QColor(0x00, 0x67, 0xA5), QColor(0xBE, 0x00, 0x32), QColor(0x00, 0x88, 0x56),
    QColor(0xF3, 0x84, 0x00), QColor(0x87, 0x56, 0x92), QColor(0xF3, 0xC3, 0x00),
    QColor(0xA1, 0xCA, 0xF1), QColor(0x88, 0x2D, 0x17), QColor(0x8D, 0xB6, 0x00),
    QColor(0xE6, 0x8F, 0xAC), QColor(0x84, 0x84, 0x82), QColor(0x60, 0x4E, 0x97),
    QColor(0xF9, 0x93, 0x79), QColor(0x2B, 0x3D, 0x26), QColor(0xC2, 0xB2, 0x80),
    QColor(0xDC, 0xD3, 0x00)};

// The entry of a sample a curve plots (NaN when the sample has none).
double valueOf(const dynamics::Sample& s, PlotDock::Quantity q, int index, double scale) {
    const Eigen::VectorXd& v = q == PlotDock::Quantity::Positions       ? s.positions
                               : q == PlotDock::Quantity::Velocities    ? s.velocities
                               : q == PlotDock::Quantity::Forces        ? s.forces
                               : q == PlotDock::Quantity::Outputs       ? s.outputs
                               : q == PlotDock::Quantity::Perturbations ? s.perturbations
                                                                        : s.activations;
    return index >= 0 && index < v.size() ? v[index] * scale : kNaN;
}

// A chart view whose clicks in the plot area report the chart position.
class ClickableChartView : public QChartView {
public:
    ClickableChartView(QChart* chart, std::function<void(const QPointF&)> onClick, QWidget* parent)
        : QChartView(chart, parent), onClick_(std::move(onClick)) {}

protected:
    void mousePressEvent(QMouseEvent* e) override {
        if (e->button() == Qt::LeftButton && chart()->plotArea().contains(e->position()))
            onClick_(e->position());
        QChartView::mousePressEvent(e);
    }

private:
    std::function<void(const QPointF&)> onClick_;
};

// Round ends and ticks for [lo, hi]: multiples of a nice step around it.
void niceAxis(QValueAxis* axis, double lo, double hi, bool keepEnds) {
    if (!(hi >= lo) || !std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * (1 + std::abs(hi))) {  // flat: a little room around the value
        const double pad = std::max(0.1 * std::abs(hi), 1e-6);
        const bool nonNegative = lo >= 0;
        lo -= pad, hi += pad;
        if (nonNegative) lo = std::max(lo, 0.0);
    }
    const double step = PlotDock::niceStep(hi - lo);
    if (!keepEnds) {
        lo = std::floor(lo / step + 1e-9) * step;
        hi = std::ceil(hi / step - 1e-9) * step;
    }
    // Fixed ticks while the range changes: the old interval over the new range could ask
    // for millions of ticks (activations' 0.05 over a force range of 0..3000).
    axis->setTickType(QValueAxis::TicksFixed);
    axis->setRange(lo, hi);
    axis->setTickAnchor(0);
    axis->setTickInterval(step);
    axis->setTickType(QValueAxis::TicksDynamic);
    axis->setLabelFormat(QStringLiteral("%g"));
}

}  // namespace

void PlotDock::Extent::add(double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x);
    y0 = std::min(y0, y), y1 = std::max(y1, y);
}

QColor PlotDock::curveColor(int i) {
    if (i >= 0 && i < kMaxCurves) return kPalette[i];
    return QColor::fromHsvF(std::fmod(0.618034 * i, 1.0), 0.75, 0.8);  // beyond: golden-angle hues
}

double PlotDock::niceStep(double range, int ticks) {
    if (!(range > 0) || !std::isfinite(range)) return 1;
    const double raw = range / std::max(1, ticks);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / magnitude;
    return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * magnitude;
}

PlotDock::PlotDock(ModelSession* session, SimulationController* controller, QWidget* parent)
    : QDockWidget(tr("Plots"), parent), session_(session), controller_(controller), cursorTime_(kNaN) {
    setObjectName(QStringLiteral("PlotDock"));
    auto* box = new QWidget(this);
    auto* layout = new QVBoxLayout(box);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* top = new QHBoxLayout;
    quantityBox_ = new QComboBox(box);
    quantityBox_->setObjectName(QStringLiteral("PlotQuantity"));
    quantityBox_->addItems({tr("Joint positions"), tr("Joint velocities"), tr("Muscle forces"),
                            tr("Muscle activations"), tr("Neuron outputs"), tr("Perturbations"),
                            tr("Eigenvalues (stability)")});
    top->addWidget(quantityBox_);
    top->addWidget(new QLabel(tr("against"), box));
    abscissaBox_ = new QComboBox(box);
    abscissaBox_->setObjectName(QStringLiteral("PlotAbscissa"));
    abscissaBox_->setToolTip(tr("The horizontal axis: time, or a joint's position"));
    top->addWidget(abscissaBox_);
    note_ = new QLabel(box);
    top->addWidget(note_, 1);
    overlayBox_ = new QCheckBox(tr("Previous runs"), box);
    overlayBox_->setObjectName(QStringLiteral("PlotOverlay"));
    overlayBox_->setChecked(true);
    overlayBox_->setToolTip(
        tr("Also draw the last %1 runs before the last resets, dashed, for comparison")
            .arg(SimulationController::kPastRuns));
    top->addWidget(overlayBox_);
    auto* save = new QPushButton(tr("Save Image…"), box);
    save->setObjectName(QStringLiteral("SavePlot"));
    save->setToolTip(tr("Save this plot and its legend as a PNG picture"));
    top->addWidget(save);
    connect(save, &QPushButton::clicked, this, &PlotDock::saveImageAs);
    layout->addLayout(top);

    chart_ = new QChart;
    chart_->legend()->setAlignment(Qt::AlignRight);
    chart_->legend()->setVisible(false);  // the list beside the plot is the legend
    chart_->setMargins(QMargins(4, 4, 4, 4));
    xAxis_ = new QValueAxis(chart_);
    yAxis_ = new QValueAxis(chart_);
    chart_->addAxis(xAxis_, Qt::AlignBottom);
    chart_->addAxis(yAxis_, Qt::AlignLeft);
    cursor_ = new QLineSeries(chart_);
    cursor_->setName(tr("shown"));
    QPen pen(Qt::gray);
    pen.setStyle(Qt::DashLine);
    cursor_->setPen(pen);
    chart_->addSeries(cursor_);
    cursor_->attachAxis(xAxis_);
    cursor_->attachAxis(yAxis_);
    picture_ = new QWidget(box);
    auto* row = new QHBoxLayout(picture_);
    row->setContentsMargins(0, 0, 0, 0);
    row->setSpacing(2);
    view_ = new ClickableChartView(
        chart_,
        [this](const QPointF& at) {
            if (quantity_ == Quantity::Eigenvalues) return;
            const int i = abscissa_.isEmpty() ? sampleNearest(chart_->mapToValue(at).x())
                                              : sampleNearestPoint(at);
            if (i >= 0) controller_->showSample(i);
        },
        picture_);
    view_->setObjectName(QStringLiteral("PlotView"));
    view_->setRenderHint(QPainter::Antialiasing);
    view_->setMinimumSize(120, 80);  // small windows stay possible (docks share the height)
    row->addWidget(view_, 1);
    legend_ = new QListWidget(picture_);
    legend_->setObjectName(QStringLiteral("PlotLegend"));
    legend_->setToolTip(tr("Tick a curve to show it, untick to hide it"));
    legend_->setFixedWidth(
        legend_->fontMetrics().horizontalAdvance(QStringLiteral("MuscleLink12B_mm")) + 40);
    legend_->setUniformItemSizes(true);
    row->addWidget(legend_);
    layout->addWidget(picture_, 1);
    setWidget(box);

    connect(legend_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
        setCurveVisible(item->data(Qt::UserRole).toString(), item->checkState() == Qt::Checked);
    });
    connect(quantityBox_, &QComboBox::currentIndexChanged, this,
            [this](int i) { setQuantity(static_cast<Quantity>(i)); });
    connect(abscissaBox_, &QComboBox::activated, this,
            [this](int i) { setAbscissa(i <= 0 ? QString() : abscissaBox_->itemText(i)); });
    connect(overlayBox_, &QCheckBox::toggled, this, &PlotDock::rebuild);
    // While a run reports its samples the curves grow at most kRunRefreshMs apart: each
    // refresh redraws whole curves, so refreshing with every batch would cost more the longer
    // the run. Anything else (the run's end, a reset, another file) shows at once.
    refreshTimer_ = new QTimer(this);
    refreshTimer_->setSingleShot(true);
    connect(refreshTimer_, &QTimer::timeout, this, &PlotDock::update);
    connect(controller_, &SimulationController::samplesChanged, this, [this] {
        trackRecordNames();
        if (!controller_->isRunning()) {
            update();
            return;
        }
        if (!refreshTimer_->isActive())
            refreshTimer_->start(std::max<qint64>(0, kRunRefreshMs - sinceUpdate_.elapsed()));
    });
    connect(controller_, &SimulationController::stateChanged, this, [this] {
        if (!controller_->isRunning() && refreshTimer_->isActive()) update();
    });
    connect(controller_, &SimulationController::sampleShown, this, &PlotDock::moveCursor);
    connect(controller_, &SimulationController::pastRunsChanged, this, [this] {
        // The record just ended is the newest past run (or they were all cleared).
        const std::size_t runs = controller_->pastRuns().size();
        if (runs == 0) pastPerturbations_.clear();
        else pastPerturbations_.push_front(recordPerturbations_);
        if (pastPerturbations_.size() > runs) pastPerturbations_.resize(runs);
        recordedSamples_ = 0;
        rebuild();
    });
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        modes_.clear();  // they were another model's
        hidden_.clear();
        rebuildAbscissaChoices();
        rebuild();
    });
    // Every new Model (open, edit, undo, reset) comes with a new Simulation: curves for its
    // DOFs and muscles, before its samples arrive.
    connect(session_, &ModelSession::simulationRebuilt, this, [this] {
        rebuildAbscissaChoices();
        rebuild();
    });
    rebuildAbscissaChoices();
    rebuild();
}

void PlotDock::setQuantity(Quantity q) {
    if (q == quantity_) return;
    quantity_ = q;
    const QSignalBlocker block(quantityBox_);
    quantityBox_->setCurrentIndex(static_cast<int>(q));
    rebuild();
}

bool PlotDock::setAbscissa(const QString& dof) {
    const int i = dof.isEmpty() ? 0 : abscissaBox_->findText(dof, Qt::MatchFixedString);
    if (i < 0) return false;
    abscissa_ = i == 0 ? QString() : abscissaBox_->itemText(i);
    abscissaBox_->setCurrentIndex(i);
    rebuild();
    return true;
}

void PlotDock::rebuildAbscissaChoices() {
    const QSignalBlocker block(abscissaBox_);
    abscissaBox_->clear();
    abscissaBox_->addItem(tr("time"));
    if (const model::Model* m = session_->model())
        for (const auto& ref : m->dofOrder())
            if (!m->dof(ref).locked)
                abscissaBox_->addItem(QString::fromStdString(m->dof(ref).name));
    const int i = abscissa_.isEmpty() ? 0 : abscissaBox_->findText(abscissa_, Qt::MatchFixedString);
    if (i <= 0) abscissa_.clear();
    abscissaBox_->setCurrentIndex(std::max(i, 0));
}

std::vector<PlotDock::Curve> PlotDock::curveSources() const {
    std::vector<Curve> out;
    const model::Model* m = session_->model();
    if (!m) return out;
    if (quantity_ == Quantity::Positions || quantity_ == Quantity::Velocities) {
        const auto order = m->dofOrder();
        for (int i = 0; i < static_cast<int>(order.size()); ++i) {
            const auto& d = m->dof(order[i]);
            if (d.locked) continue;  // constant: nothing to see
            const bool rotation = d.type == model::DofType::Rotation;
            out.push_back({QString::fromStdString(d.name), i, rotation ? 180 / std::numbers::pi : 1.0});
        }
    } else if (quantity_ == Quantity::Outputs) {
        for (int i = 0; i < static_cast<int>(m->neurons.size()); ++i)
            out.push_back({QString::fromStdString(m->neurons[i].name), i, 1.0});
    } else if (quantity_ == Quantity::Perturbations) {
        // The shape's value as recorded (<name>_value): N, N m, m or rad, without EqWrench.
        for (int i = 0; i < static_cast<int>(m->perturbations.size()); ++i)
            out.push_back({QString::fromStdString(m->perturbations[i].name), i, 1.0});
    } else {
        for (int i = 0; i < static_cast<int>(m->muscles.size()); ++i)
            out.push_back({QString::fromStdString(m->muscles[i].name), i, 1.0});
    }
    return out;
}

PlotDock::Abscissa PlotDock::abscissaSource() const {
    Abscissa a;
    const model::Model* m = session_->model();
    if (abscissa_.isEmpty() || !m) return a;
    const auto order = m->dofOrder();
    for (int i = 0; i < static_cast<int>(order.size()); ++i)
        if (io::equalsIgnoreCase(m->dof(order[i]).name, abscissa_.toStdString())) {
            a.index = i;
            a.scale =
                m->dof(order[i]).type == model::DofType::Rotation ? 180 / std::numbers::pi : 1.0;
        }
    return a;
}

QString PlotDock::valueTitle() const {
    bool rotations = false, translations = false;
    for (const Curve& c : sources_) (c.scale != 1.0 ? rotations : translations) = true;
    switch (quantity_) {
        case Quantity::Positions:
            return rotations && translations ? tr("position (°, m)")
                   : translations            ? tr("position (m)")
                                             : tr("angle (°)");
        case Quantity::Velocities:
            return rotations && translations ? tr("velocity (°/s, m/s)")
                   : translations            ? tr("velocity (m/s)")
                                             : tr("velocity (°/s)");
        case Quantity::Forces: return tr("force (N)");
        case Quantity::Activations: return tr("activation");
        case Quantity::Outputs: return tr("neuron output");
        case Quantity::Perturbations: {
            const model::Model* m = session_->model();
            QStringList units;
            if (m)
                for (const auto& p : m->perturbations) {
                    QString unit = p.type == model::PerturbationType::Force    ? tr("N")
                                   : p.type == model::PerturbationType::Moment ? tr("N m")
                                                                               : tr("m");
                    if (p.type == model::PerturbationType::Motion && p.dof >= 0 &&
                        p.dof < static_cast<int>(m->dofOrder().size()) &&
                        m->dof(m->dofOrder()[p.dof]).type == model::DofType::Rotation)
                        unit = tr("rad");
                    if (!units.contains(unit)) units << unit;
                }
            return units.isEmpty() ? tr("perturbation")
                                   : tr("perturbation (%1)").arg(units.join(QStringLiteral(", ")));
        }
        case Quantity::Eigenvalues: break;
    }
    return {};
}

void PlotDock::setStability(const analysis::StabilityReport& report) {
    modes_ = report.modes;
    if (quantity_ == Quantity::Eigenvalues) rebuild();
}

void PlotDock::trackRecordNames() {
    const std::size_t n = controller_->samples().size();
    // A record starts (its first samples): its perturbations are the model's now.
    if (n > 0 && (recordedSamples_ == 0 || n < recordedSamples_)) {
        recordPerturbations_.clear();
        if (const model::Model* m = session_->model())
            for (const auto& p : m->perturbations) recordPerturbations_.push_back(p.name);
    }
    recordedSamples_ = n;
}

void PlotDock::setCurveVisible(const QString& name, bool visible) {
    if (visible) hidden_.remove(name);
    else hidden_.insert(name);
    for (int k = 0; k < static_cast<int>(curves_.size()); ++k)
        if (curves_[k]->name() == name) curves_[k]->setVisible(visible);
    for (QListWidgetItem* item : legend_->findItems(name, Qt::MatchExactly)) {
        const QSignalBlocker block(legend_);
        item->setCheckState(visible ? Qt::Checked : Qt::Unchecked);
    }
    rebuildOverlays();
    fitAxes();
    moveCursor();
}

void PlotDock::clearSeries() {
    for (auto* list : {&curves_, &overlays_})
        for (QLineSeries* s : *list) {
            chart_->removeSeries(s);
            delete s;
        }
    curves_.clear();
    overlays_.clear();
    curveExtents_.clear();
    overlayExtents_.clear();
    for (QScatterSeries* s : points_) {
        chart_->removeSeries(s);
        delete s;
    }
    points_.clear();
}

void PlotDock::rebuild() {
    clearSeries();
    const bool eigenvalues = quantity_ == Quantity::Eigenvalues;
    legend_->setVisible(!eigenvalues);
    chart_->legend()->setVisible(eigenvalues);
    abscissaBox_->setEnabled(!eigenvalues);
    overlayBox_->setEnabled(!eigenvalues);
    if (eigenvalues) {
        showEigenvalues();
        return;
    }
    plotted_ = 0;
    sources_ = curveSources();
    const int total = static_cast<int>(sources_.size());
    if (total > kMaxCurves) sources_.resize(kMaxCurves);
    note_->setText(total > kMaxCurves ? tr("the first %1 of %2").arg(kMaxCurves).arg(total) : QString());
    yAxis_->setTitleText(valueTitle());
    const Abscissa a = abscissaSource();
    xAxis_->setTitleText(
        a.index < 0 ? tr("time (s)")
                    : QStringLiteral("%1 (%2)").arg(abscissa_, a.scale != 1.0 ? tr("°") : tr("m")));
    rebuildOverlays();  // first: behind the current curves
    for (int i = 0; i < static_cast<int>(sources_.size()); ++i) {
        auto* s = new QLineSeries;
        s->setName(sources_[i].name);
        s->setPen(QPen(curveColor(i), 2));
        chart_->addSeries(s);
        s->attachAxis(xAxis_);
        s->attachAxis(yAxis_);
        s->setVisible(!hidden_.contains(sources_[i].name));
        curves_ << s;
        curveExtents_.emplace_back();
    }
    for (QLegendMarker* m : chart_->legend()->markers()) m->setVisible(false);
    rebuildLegend();
    update();
}

void PlotDock::rebuildLegend() {
    const QSignalBlocker block(legend_);
    legend_->clear();
    for (int i = 0; i < static_cast<int>(sources_.size()); ++i) {
        QPixmap swatch(14, 14);
        swatch.fill(curveColor(i));
        auto* item = new QListWidgetItem(QIcon(swatch), sources_[i].name, legend_);
        item->setData(Qt::UserRole, sources_[i].name);
        item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
        item->setCheckState(hidden_.contains(sources_[i].name) ? Qt::Unchecked : Qt::Checked);
    }
}

void PlotDock::rebuildOverlays() {
    for (QLineSeries* s : overlays_) {
        chart_->removeSeries(s);
        delete s;
    }
    overlays_.clear();
    overlayExtents_.clear();
    if (!overlayBox_->isChecked() || quantity_ == Quantity::Eigenvalues) return;
    const bool dofs = quantity_ == Quantity::Positions || quantity_ == Quantity::Velocities;
    const Abscissa a = abscissaSource();
    const auto& runs = controller_->pastRuns();
    for (int k = 0; k < static_cast<int>(runs.size()); ++k) {
        const SimulationController::PastRun& run = runs[k];
        auto find = [](const std::vector<std::string>& names, const QString& name) {
            for (int i = 0; i < static_cast<int>(names.size()); ++i)
                if (io::equalsIgnoreCase(names[i], name.toStdString())) return i;
            return -1;
        };
        const int x = a.index < 0 ? -1 : find(run.dofs, abscissa_);
        if (a.index >= 0 && x < 0) continue;  // that run has no such DOF
        for (int i = 0; i < static_cast<int>(sources_.size()); ++i) {
            if (hidden_.contains(sources_[i].name)) continue;
            static const std::vector<std::string> none;
            const std::vector<std::string>& perturbations =
                k < static_cast<int>(pastPerturbations_.size()) ? pastPerturbations_[k] : none;
            const int index = find(dofs                                   ? run.dofs
                                   : quantity_ == Quantity::Outputs       ? run.neurons
                                   : quantity_ == Quantity::Perturbations ? perturbations
                                                                          : run.muscles,
                                   sources_[i].name);
            if (index < 0) continue;
            QColor colour = curveColor(i);
            colour.setAlpha(170 - 45 * k);
            QPen pen(colour, 1.5);
            pen.setStyle(k == 0 ? Qt::DashLine : Qt::DotLine);
            auto* s = new QLineSeries;
            s->setName(tr("%1 (run −%2)").arg(sources_[i].name).arg(k + 1));
            s->setPen(pen);
            Extent e;
            QList<QPointF> points;
            points.reserve(static_cast<int>(run.samples.size()));
            for (const dynamics::Sample& sample : run.samples) {
                const double y = valueOf(sample, quantity_, index, sources_[i].scale);
                const double px =
                    x < 0 ? sample.time : valueOf(sample, Quantity::Positions, x, a.scale);
                if (!std::isfinite(y) || !std::isfinite(px)) continue;
                points << QPointF(px, y);
                e.add(px, y);
            }
            s->append(points);
            chart_->addSeries(s);
            s->attachAxis(xAxis_);
            s->attachAxis(yAxis_);
            overlays_ << s;
            overlayExtents_.push_back(e);
        }
    }
    for (QLegendMarker* m : chart_->legend()->markers()) m->setVisible(false);
}

void PlotDock::showEigenvalues() {
    plotted_ = 0;
    cursor_->clear();
    cursorTime_ = kNaN;
    xAxis_->setTitleText(tr("real part (1/s)"));
    yAxis_->setTitleText(tr("imaginary (rad/s)"));
    note_->setText(modes_.empty() ? tr("no stability analysis yet: Tools → Stability Analysis (Shift+F6)")
                                  : tr("%1 eigenvalues of the last stability analysis").arg(modes_.size()));
    const std::pair<QString, QColor> kinds[] = {
        {tr("stable"), QColor(0, 110, 200)}, {tr("unstable"), QColor(210, 40, 30)}, {tr("neutral"), Qt::darkGray}};
    double reMin = -1, reMax = 1, imMax = 1;
    for (const auto& [name, colour] : kinds) {
        auto* s = new QScatterSeries;
        s->setName(name);
        s->setColor(colour);
        s->setBorderColor(colour);
        s->setMarkerSize(9);
        chart_->addSeries(s);
        s->attachAxis(xAxis_);
        s->attachAxis(yAxis_);
        points_ << s;
    }
    for (QLegendMarker* m : chart_->legend()->markers(cursor_)) m->setVisible(false);
    for (const analysis::Mode& m : modes_) {
        const bool unstable = m.type == analysis::ModeType::UNM || m.type == analysis::ModeType::UOM;
        const bool neutral = m.type == analysis::ModeType::RBM || m.type == analysis::ModeType::POM;
        points_[unstable ? 1 : neutral ? 2 : 0]->append(m.re, m.im);
        reMin = std::min(reMin, m.re);
        reMax = std::max(reMax, m.re);
        imMax = std::max(imMax, std::abs(m.im));
    }
    const double pad = 0.08 * (reMax - reMin);
    niceAxis(xAxis_, reMin - pad, reMax + pad, false);
    niceAxis(yAxis_, -1.15 * imMax, 1.15 * imMax, false);
}

void PlotDock::update() {
    refreshTimer_->stop();
    sinceUpdate_.start();
    if (quantity_ == Quantity::Eigenvalues) return;  // not a function of the samples
    const auto& samples = controller_->samples();
    const int n = static_cast<int>(samples.size());
    // A continuation keeps what is plotted; anything else (a reset, samples dropped, a new
    // file) starts again.
    if (plotted_ > 0 && (n < plotted_ || samples[plotted_ - 1].time != lastTime_)) {
        rebuild();
        return;
    }
    if (n > plotted_) {
        const Abscissa a = abscissaSource();
        for (int k = 0; k < static_cast<int>(curves_.size()); ++k) {
            const Curve& c = sources_[k];
            // One replace, not append: QXYSeries::append(QList) redraws the whole curve
            // (its path and its stroke) once per point, which made each batch of a run cost
            // its size times the samples so far.
            QList<QPointF> points = curves_[k]->points();
            points.reserve(points.size() + n - plotted_);
            for (int i = plotted_; i < n; ++i) {
                const dynamics::Sample& s = samples[i];
                const double y = valueOf(s, quantity_, c.index, c.scale);
                const double x =
                    a.index < 0 ? s.time : valueOf(s, Quantity::Positions, a.index, a.scale);
                if (!std::isfinite(y) || !std::isfinite(x)) continue;
                curveExtents_[k].add(x, y);
                points << QPointF(x, y);
            }
            curves_[k]->replace(points);
        }
        plotted_ = n;
        lastTime_ = samples[n - 1].time;
    }
    fitAxes();
    moveCursor();
}

void PlotDock::fitAxes() {
    if (quantity_ == Quantity::Eigenvalues) return;
    Extent all;
    for (int k = 0; k < static_cast<int>(curves_.size()); ++k)
        if (curves_[k]->isVisible() && curveExtents_[k].x1 >= curveExtents_[k].x0) {
            all.add(curveExtents_[k].x0, curveExtents_[k].y0);
            all.add(curveExtents_[k].x1, curveExtents_[k].y1);
        }
    for (std::size_t k = 0; k < overlayExtents_.size(); ++k)
        if (overlayExtents_[k].x1 >= overlayExtents_[k].x0) {
            all.add(overlayExtents_[k].x0, overlayExtents_[k].y0);
            all.add(overlayExtents_[k].x1, overlayExtents_[k].y1);
        }
    if (!(all.x1 >= all.x0)) {  // nothing shown yet
        niceAxis(xAxis_, 0, 1, false);
        niceAxis(yAxis_, 0, 1, false);
        return;
    }
    const bool time = abscissa_.isEmpty();
    // Time runs exactly over the samples (ticks at round times); the rest ends on round values.
    if (time) niceAxis(xAxis_, all.x0, all.x1 > all.x0 ? all.x1 : all.x0 + 1, true);
    else niceAxis(xAxis_, all.x0, all.x1, false);
    niceAxis(yAxis_, all.y0, all.y1, false);
}

void PlotDock::moveCursor() {
    if (quantity_ == Quantity::Eigenvalues) return;
    const int i = controller_->shownSample();
    const auto& samples = controller_->samples();
    if (i < 0 || i >= static_cast<int>(samples.size())) {
        cursor_->clear();
        cursorTime_ = kNaN;
        return;
    }
    cursorTime_ = samples[i].time;
    const Abscissa a = abscissaSource();
    const double x =
        a.index < 0 ? cursorTime_ : valueOf(samples[i], Quantity::Positions, a.index, a.scale);
    cursor_->replace(QList<QPointF>{{x, yAxis_->min()}, {x, yAxis_->max()}});
}

bool PlotDock::saveImage(const QString& path, QString* error) const {
    const QImage image = picture_->grab().toImage();
    QSaveFile file(path);  // a temporary file renamed over path: never half a picture
    if (!file.open(QIODevice::WriteOnly)) {
        if (error) *error = file.errorString();
        return false;
    }
    if (!image.save(&file, "PNG")) {
        file.cancelWriting();
        if (error) *error = tr("the picture could not be encoded as PNG");
        return false;
    }
    if (!file.commit()) {
        if (error) *error = file.errorString();
        return false;
    }
    return true;
}

void PlotDock::saveImageAs() {
    QString path = QFileDialog::getSaveFileName(this, tr("Save Plot"), QStringLiteral("plot.png"),
                                                tr("PNG pictures (*.png)"));
    if (path.isEmpty()) return;
    if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".png");
    QString error;
    if (!saveImage(path, &error))
        QMessageBox::warning(this, tr("Save Plot"), tr("Cannot save %1: %2").arg(path, error));
}

int PlotDock::sampleNearest(double t) const {
    const auto& samples = controller_->samples();
    if (samples.empty()) return -1;
    const auto it = std::lower_bound(samples.begin(), samples.end(), t,
                                     [](const dynamics::Sample& s, double v) { return s.time < v; });
    int i = static_cast<int>(it - samples.begin());
    if (i >= static_cast<int>(samples.size())) return static_cast<int>(samples.size()) - 1;
    if (i > 0 && std::abs(samples[i - 1].time - t) <= std::abs(samples[i].time - t)) --i;
    return i;
}

int PlotDock::sampleNearestPoint(const QPointF& at) const {
    int best = -1;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (QLineSeries* s : curves_) {
        if (!s->isVisible()) continue;
        const QList<QPointF> points = s->points();
        for (int i = 0; i < static_cast<int>(points.size()); ++i) {
            const QPointF d = chart_->mapToPosition(points[i], s) - at;
            const double distance = d.x() * d.x() + d.y() * d.y();
            if (distance < bestDistance) bestDistance = distance, best = i;
        }
    }
    return best < static_cast<int>(controller_->samples().size()) ? best : -1;
}

}  // namespace sinew::gui
