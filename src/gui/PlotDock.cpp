#include "PlotDock.h"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QImage>
#include <QMessageBox>
#include <QPushButton>
#include <QSaveFile>
#include <QHBoxLayout>
#include <QLabel>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPen>
#include <QScatterSeries>
#include <QValueAxis>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "ModelSession.h"
#include "SimulationController.h"

namespace sinew::gui {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A chart view whose clicks pick a time.
class TimeChartView : public QChartView {
public:
    TimeChartView(QChart* chart, std::function<void(double)> onClick, QWidget* parent)
        : QChartView(chart, parent), onClick_(std::move(onClick)) {}

protected:
    void mousePressEvent(QMouseEvent* e) override {
        if (e->button() == Qt::LeftButton && chart()->plotArea().contains(e->position()))
            onClick_(chart()->mapToValue(e->position()).x());
        QChartView::mousePressEvent(e);
    }

private:
    std::function<void(double)> onClick_;
};

}  // namespace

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
                            tr("Muscle activations"), tr("Eigenvalues (stability)")});
    top->addWidget(quantityBox_);
    note_ = new QLabel(box);
    top->addWidget(note_, 1);
    auto* save = new QPushButton(tr("Save Image…"), box);
    save->setObjectName(QStringLiteral("SavePlot"));
    save->setToolTip(tr("Save this plot as a PNG picture"));
    top->addWidget(save);
    connect(save, &QPushButton::clicked, this, &PlotDock::saveImageAs);
    layout->addLayout(top);

    chart_ = new QChart;
    chart_->legend()->setAlignment(Qt::AlignRight);
    chart_->setMargins(QMargins(4, 4, 4, 4));
    timeAxis_ = new QValueAxis(chart_);
    timeAxis_->setTitleText(tr("time (s)"));
    valueAxis_ = new QValueAxis(chart_);
    chart_->addAxis(timeAxis_, Qt::AlignBottom);
    chart_->addAxis(valueAxis_, Qt::AlignLeft);
    cursor_ = new QLineSeries(chart_);
    cursor_->setName(tr("shown"));
    QPen pen(Qt::gray);
    pen.setStyle(Qt::DashLine);
    cursor_->setPen(pen);
    chart_->addSeries(cursor_);
    cursor_->attachAxis(timeAxis_);
    cursor_->attachAxis(valueAxis_);
    for (QLegendMarker* m : chart_->legend()->markers(cursor_)) m->setVisible(false);
    auto* view = new TimeChartView(chart_, [this](double t) {
        if (quantity_ == Quantity::Eigenvalues) return;
        const int i = sampleNearest(t);
        if (i >= 0) controller_->showSample(i);
    }, box);
    view->setObjectName(QStringLiteral("PlotView"));
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumSize(120, 80);  // small windows stay possible (docks share the height)
    layout->addWidget(view, 1);
    view_ = view;
    setWidget(box);

    connect(quantityBox_, &QComboBox::currentIndexChanged, this,
            [this](int i) { setQuantity(static_cast<Quantity>(i)); });
    connect(controller_, &SimulationController::samplesChanged, this, &PlotDock::update);
    connect(controller_, &SimulationController::sampleShown, this, &PlotDock::moveCursor);
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        modes_.clear();  // they were another model's
        rebuild();
    });
    // Every new Model (open, edit, undo, reset) comes with a new Simulation: curves for its
    // DOFs and muscles, before its samples arrive.
    connect(session_, &ModelSession::simulationRebuilt, this, &PlotDock::rebuild);
    rebuild();
}

void PlotDock::setQuantity(Quantity q) {
    if (q == quantity_) return;
    quantity_ = q;
    const QSignalBlocker block(quantityBox_);
    quantityBox_->setCurrentIndex(static_cast<int>(q));
    rebuild();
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
    } else {
        for (int i = 0; i < static_cast<int>(m->muscles.size()); ++i)
            out.push_back({QString::fromStdString(m->muscles[i].name), i, 1.0});
    }
    return out;
}

void PlotDock::setStability(const analysis::StabilityReport& report) {
    modes_ = report.modes;
    if (quantity_ == Quantity::Eigenvalues) rebuild();
}

void PlotDock::rebuild() {
    for (QLineSeries* s : curves_) {
        chart_->removeSeries(s);
        delete s;
    }
    curves_.clear();
    for (QScatterSeries* s : points_) {
        chart_->removeSeries(s);
        delete s;
    }
    points_.clear();
    if (quantity_ == Quantity::Eigenvalues) {
        showEigenvalues();
        return;
    }
    timeAxis_->setTitleText(tr("time (s)"));
    plotted_ = 0;
    minValue_ = std::numeric_limits<double>::infinity();
    maxValue_ = -std::numeric_limits<double>::infinity();
    sources_ = curveSources();
    const int total = static_cast<int>(sources_.size());
    if (total > kMaxCurves) sources_.resize(kMaxCurves);
    note_->setText(total > kMaxCurves ? tr("the first %1 of %2").arg(kMaxCurves).arg(total) : QString());
    static const char* titles[] = {QT_TR_NOOP("position (deg; m for translations)"),
                                   QT_TR_NOOP("velocity (deg/s; m/s)"), QT_TR_NOOP("force (N)"),
                                   QT_TR_NOOP("activation")};
    valueAxis_->setTitleText(tr(titles[static_cast<int>(quantity_)]));
    for (const Curve& c : sources_) {
        auto* s = new QLineSeries;
        s->setName(c.name);
        chart_->addSeries(s);
        s->attachAxis(timeAxis_);
        s->attachAxis(valueAxis_);
        curves_ << s;
    }
    update();
}

void PlotDock::showEigenvalues() {
    plotted_ = 0;
    cursor_->clear();
    cursorTime_ = kNaN;
    timeAxis_->setTitleText(tr("real part (1/s)"));
    valueAxis_->setTitleText(tr("imaginary part (rad/s)"));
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
        s->attachAxis(timeAxis_);
        s->attachAxis(valueAxis_);
        points_ << s;
    }
    for (const analysis::Mode& m : modes_) {
        const bool unstable = m.type == analysis::ModeType::UNM || m.type == analysis::ModeType::UOM;
        const bool neutral = m.type == analysis::ModeType::RBM || m.type == analysis::ModeType::POM;
        points_[unstable ? 1 : neutral ? 2 : 0]->append(m.re, m.im);
        reMin = std::min(reMin, m.re);
        reMax = std::max(reMax, m.re);
        imMax = std::max(imMax, std::abs(m.im));
    }
    const double pad = 0.08 * (reMax - reMin);
    timeAxis_->setRange(reMin - pad, reMax + pad);
    valueAxis_->setRange(-1.15 * imMax, 1.15 * imMax);
    timeAxis_->applyNiceNumbers();
    valueAxis_->applyNiceNumbers();
}

void PlotDock::update() {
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
        for (int k = 0; k < static_cast<int>(curves_.size()); ++k) {
            const Curve& c = sources_[k];
            QList<QPointF> points;
            points.reserve(n - plotted_);
            for (int i = plotted_; i < n; ++i) {
                const dynamics::Sample& s = samples[i];
                const Eigen::VectorXd& v = quantity_ == Quantity::Positions    ? s.positions
                                           : quantity_ == Quantity::Velocities ? s.velocities
                                           : quantity_ == Quantity::Forces     ? s.forces
                                                                               : s.activations;
                if (c.index >= v.size()) continue;
                const double y = v[c.index] * c.scale;
                minValue_ = std::min(minValue_, y);
                maxValue_ = std::max(maxValue_, y);
                points << QPointF(s.time, y);
            }
            curves_[k]->append(points);
        }
        plotted_ = n;
        lastTime_ = samples[n - 1].time;
    }
    fitAxes();
    moveCursor();
}

void PlotDock::fitAxes() {
    const auto& samples = controller_->samples();
    if (samples.empty() || !(maxValue_ >= minValue_)) {
        timeAxis_->setRange(0, 1);
        valueAxis_->setRange(0, 1);
        return;
    }
    const double t0 = samples.front().time, t1 = samples.back().time;
    timeAxis_->setRange(t0, t1 > t0 ? t1 : t0 + 1);
    const double pad = std::max({1e-9, 0.05 * (maxValue_ - minValue_),
                                 1e-3 * std::max(std::abs(minValue_), std::abs(maxValue_))});
    valueAxis_->setRange(minValue_ - pad, maxValue_ + pad);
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
    cursor_->replace(QList<QPointF>{{cursorTime_, valueAxis_->min()}, {cursorTime_, valueAxis_->max()}});
}

bool PlotDock::saveImage(const QString& path, QString* error) const {
    const QImage image = view_->grab().toImage();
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

}  // namespace sinew::gui
