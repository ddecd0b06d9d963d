#include "AtlasDock.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>
#include <QToolTip>
#include <QVBoxLayout>
#include <cmath>
#include <exception>

#include "session/ModelSession.h"
#include "sinew/render/HeatMap.h"

namespace sinew::gui {

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;
// Postures per axis: 1000 x 1000 is the most the atlas computes (a million postures).
constexpr int kMaxCount = 1000;

QString number(double v, int digits = 6) { return QString::number(v, 'g', digits); }

}  // namespace

// The heat map's picture: drawn at the widget's size, the mouse reported to the dock.
class AtlasDock::View : public QWidget {
public:
    explicit View(AtlasDock* dock) : QWidget(dock), dock_(dock) {
        setObjectName(QStringLiteral("AtlasHeatMap"));
        setMouseTracking(true);
        setMinimumSize(300, 170);
        setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    }

protected:
    void paintEvent(QPaintEvent*) override {
        QPainter p(this);
        p.fillRect(rect(), Qt::white);
        if (!dock_->picture_.isNull()) {
            p.drawImage(QPointF(0, 0), dock_->picture_);
            return;
        }
        p.setPen(palette().color(QPalette::PlaceholderText));
        p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap,
                   tr("Choose one or two DOFs and press Compute: each posture is equilibrated "
                      "(F6) and analysed, and its rightmost eigenvalue is drawn here."));
    }
    void resizeEvent(QResizeEvent*) override { dock_->redraw(); }
    void mouseMoveEvent(QMouseEvent* e) override { dock_->hovered(e->position()); }
    void mousePressEvent(QMouseEvent* e) override {
        if (e->button() == Qt::LeftButton) dock_->clicked(e->position());
    }

private:
    AtlasDock* dock_;
};

AtlasDock::AtlasDock(ModelSession* session, QWidget* parent)
    : QDockWidget(tr("Stability Atlas"), parent), session_(session) {
    setObjectName(QStringLiteral("AtlasDock"));
    // The settings in a column beside the picture: the dock shares the bottom area with the
    // log and the plots, wide and low.
    auto* body = new QWidget(this);
    auto* outer = new QVBoxLayout(body);
    auto* columns = new QHBoxLayout;
    auto* layout = new QVBoxLayout;
    auto* grid = new QGridLayout;
    const QString headers[] = {tr("DOF"), tr("From"), tr("To"), tr("N")};
    for (int c = 0; c < 4; ++c) grid->addWidget(new QLabel(headers[c], body), 0, c + 1);
    const QString names[] = {tr("Axis 1"), tr("Axis 2")};
    for (int a = 0; a < 2; ++a) {
        Axis& ax = axes_[a];
        ax.dof = new QComboBox(body);
        ax.dof->setObjectName(QStringLiteral("AtlasDof%1").arg(a + 1));
        ax.dof->setToolTip(a == 0 ? tr("The DOF swept along the heat map's x (its y with two)")
                                  : tr("A second DOF, swept along x (none: one DOF)"));
        ax.from = new QDoubleSpinBox(body);
        ax.to = new QDoubleSpinBox(body);
        ax.count = new QSpinBox(body);
        ax.from->setObjectName(QStringLiteral("AtlasFrom%1").arg(a + 1));
        ax.to->setObjectName(QStringLiteral("AtlasTo%1").arg(a + 1));
        ax.count->setObjectName(QStringLiteral("AtlasCount%1").arg(a + 1));
        ax.count->setRange(1, kMaxCount);
        ax.count->setValue(a == 0 ? 7 : 5);
        ax.count->setToolTip(tr("Postures along this axis, from and to included"));
        grid->addWidget(new QLabel(names[a], body), a + 1, 0);
        grid->addWidget(ax.dof, a + 1, 1);
        grid->addWidget(ax.from, a + 1, 2);
        grid->addWidget(ax.to, a + 1, 3);
        grid->addWidget(ax.count, a + 1, 4);
        connect(ax.dof, &QComboBox::currentIndexChanged, this, [this, a] { dofChosen(a); });
    }
    grid->setColumnStretch(1, 1);
    layout->addLayout(grid);

    auto* row = new QHBoxLayout;
    compute_ = new QPushButton(tr("Compute"), body);
    compute_->setObjectName(QStringLiteral("AtlasCompute"));
    compute_->setToolTip(
        tr("Equilibrate (F6) and analyse the stability at every posture of the "
           "grid, on worker threads; Stop keeps what is finished"));
    progress_ = new QProgressBar(body);
    progress_->setObjectName(QStringLiteral("AtlasProgress"));
    progress_->setRange(0, 1);
    progress_->setValue(0);
    progress_->setFormat(tr("%v of %m"));
    summary_ = new QLabel(body);
    summary_->setObjectName(QStringLiteral("AtlasSummary"));
    summary_->setWordWrap(true);
    row->addWidget(compute_);
    row->addWidget(progress_, 1);
    layout->addLayout(row);
    layout->addWidget(summary_);
    layout->addStretch(1);
    columns->addLayout(layout);
    view_ = new View(this);
    view_->setParent(body);
    columns->addWidget(view_, 1);
    outer->addLayout(columns, 1);
    cellLabel_ = new QLabel(body);
    cellLabel_->setObjectName(QStringLiteral("AtlasCell"));
    cellLabel_->setWordWrap(true);
    cellLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    cellLabel_->setText(
        tr("Hover a cell to see its posture; click one to go there and "
           "equilibrate."));
    outer->addWidget(cellLabel_);
    setWidget(body);

    // Points arrive many per second: the picture follows at most every 50 ms.
    redrawTimer_ = new QTimer(this);
    redrawTimer_->setSingleShot(true);
    redrawTimer_->setInterval(50);
    connect(redrawTimer_, &QTimer::timeout, this, &AtlasDock::redraw);

    connect(compute_, &QPushButton::clicked, this, [this] {
        if (isComputing()) {
            stop();
            return;
        }
        QString error;
        if (!compute(&error)) summary_->setText(tr("Not computed: %1").arg(error));
    });
    // Another model: what was computed belongs to the old one.
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        stopAndWait();
        clearAtlas();
        refreshDofs();
    });
    // An edit may lock, add or remove DOFs; the atlas shown stays (it is of the Model as it
    // was when Compute was pressed).
    connect(session_, &ModelSession::documentChanged, this, [this] { refreshDofs(); });
    refreshDofs();
}

AtlasDock::~AtlasDock() {
    // Only the worker: the session (a sibling in the main window) may be gone already.
    if (!worker_) return;
    worker_->stop.store(true);
    if (worker_->thread.joinable()) worker_->thread.join();
}

QString AtlasDock::summary() const { return summary_->text(); }

bool AtlasDock::isRotation(const std::string& dof) const {
    const model::Model* m = model_ ? model_.get() : session_->model();
    if (!m) return true;
    const auto ref = m->findDof(dof);
    return !ref || m->dof(*ref).type == model::DofType::Rotation;
}

void AtlasDock::refreshDofs() {
    const model::Model* m = session_->model();
    for (int a = 0; a < 2; ++a) {
        QComboBox* box = axes_[a].dof;
        const QString current = box->currentData().toString();
        {
            const QSignalBlocker block(box);
            box->clear();
            if (a == 1) box->addItem(tr("(none)"), QString());
            if (m)
                for (const auto& b : m->bodies)
                    for (const auto& d : b.dofs)
                        if (!d.locked) {
                            const QString name = QString::fromStdString(d.name);
                            box->addItem(name, name);
                        }
            const int keep = box->findData(current);
            box->setCurrentIndex(keep >= 0 ? keep : 0);
        }
        dofChosen(a);
    }
    updateEnabled();
}

void AtlasDock::dofChosen(int a) {
    Axis& ax = axes_[a];
    const QString dof = ax.dof->currentData().toString();
    if (dof.isEmpty()) {
        updateEnabled();
        return;
    }
    const model::Model* m = session_->model();
    const auto ref = m ? m->findDof(dof.toStdString()) : std::nullopt;
    const int unit = !ref || m->dof(*ref).type == model::DofType::Rotation ? 1 : 0;
    if (unit != ax.unit) {  // new units: new ranges and a sweep that suits them
        ax.unit = unit;
        for (QDoubleSpinBox* box : {ax.from, ax.to}) {
            box->setDecimals(unit ? 2 : 4);
            box->setRange(unit ? -3600 : -1000, unit ? 3600 : 1000);
            box->setSuffix(unit ? QStringLiteral("°") : QStringLiteral(" m"));
            box->setSingleStep(unit ? 5 : 0.01);
        }
        ax.from->setValue(unit ? -30 : -0.1);
        ax.to->setValue(unit ? 30 : 0.1);
    }
    updateEnabled();
}

void AtlasDock::updateEnabled() {
    const bool model = session_->hasModel(), running = isComputing();
    for (int a = 0; a < 2; ++a) {
        const bool on = a == 0 || !axes_[a].dof->currentData().toString().isEmpty();
        axes_[a].dof->setEnabled(model && !running);
        for (QWidget* w : {static_cast<QWidget*>(axes_[a].from), static_cast<QWidget*>(axes_[a].to),
                           static_cast<QWidget*>(axes_[a].count)})
            w->setEnabled(model && !running && on && axes_[a].dof->count() > 0);
    }
    compute_->setEnabled(running ? !worker_->stop.load() : model && axes_[0].dof->count() > 0);
    compute_->setText(running ? (worker_->stop.load() ? tr("Stopping…") : tr("Stop"))
                              : tr("Compute"));
}

bool AtlasDock::sweepAxes(std::vector<analysis::AtlasAxis>& axes, QString* error) const {
    auto fail = [&](const QString& why) {
        if (error) *error = why;
        return false;
    };
    axes.clear();
    for (int a = 0; a < 2; ++a) {
        const Axis& ax = axes_[a];
        const QString dof = ax.dof->currentData().toString();
        if (dof.isEmpty()) {
            if (a == 0) return fail(tr("the model has no unlocked DOF to sweep"));
            continue;
        }
        if (a == 1 && dof == axes_[0].dof->currentData().toString())
            return fail(
                tr("both axes sweep %1: choose another DOF for axis 2, or (none)").arg(dof));
        const double scale = ax.unit == 0 ? 1.0 : kDegree;
        axes.push_back({dof.toStdString(), ax.from->value() * scale, ax.to->value() * scale,
                        ax.count->value()});
    }
    return true;
}

bool AtlasDock::compute(QString* error) {
    auto fail = [&](const QString& why) {
        if (error) *error = why;
        return false;
    };
    if (!session_->model()) return fail(tr("no model is open"));
    if (isComputing()) return fail(tr("the atlas is being computed"));
    std::vector<analysis::AtlasAxis> axes;
    if (!sweepAxes(axes, error)) return false;
    clearAtlas();
    model_ = std::make_shared<const model::Model>(*session_->model());
    // The table as it fills in: every posture, none computed yet.
    atlas_.axes = axes;
    std::size_t total = 1;
    for (const auto& ax : axes) total *= static_cast<std::size_t>(ax.count);
    atlas_.points.resize(total);
    for (std::size_t i = 0; i < total; ++i) {
        std::vector<double>& p = atlas_.points[i].posture;
        p.resize(axes.size());
        std::size_t rest = i;
        for (std::size_t a = axes.size(); a-- > 0;) {
            p[a] = axes[a].value(static_cast<int>(rest % axes[a].count));
            rest /= axes[a].count;
        }
    }
    progress_->setRange(0, static_cast<int>(total));
    progress_->setValue(0);
    summary_->setText(tr("Computing %1 postures…").arg(total));

    worker_ = std::make_unique<Worker>();
    const quint64 run = ++run_;
    Worker* worker = worker_.get();
    std::shared_ptr<const model::Model> model = model_;
    worker->thread = std::thread([this, worker, model, axes, run] {
        auto result = std::make_shared<analysis::StabilityAtlas>();
        try {
            analysis::AtlasOptions options;
            options.stop = &worker->stop;
            // Each point is posted to the GUI thread as it finishes (a copy: the table the
            // atlas fills is its own).
            options.pointDone = [this, run](std::size_t i, const analysis::AtlasPoint& p) {
                QMetaObject::invokeMethod(
                    this, [this, run, i, p] { pointArrived(run, i, p); }, Qt::QueuedConnection);
            };
            *result = analysis::computeStabilityAtlas(*model, axes, options);
        } catch (const std::exception& e) {
            result->error = e.what();
        }
        QMetaObject::invokeMethod(
            this, [this, run, result] { runEnded(run, result); }, Qt::QueuedConnection);
    });
    updateEnabled();
    redraw();
    return true;
}

void AtlasDock::stop() {
    if (!worker_) return;
    worker_->stop.store(true);
    summary_->setText(tr("Stopping: the postures begun are being finished…"));
    updateEnabled();
}

void AtlasDock::stopAndWait() {
    if (!worker_) return;
    worker_->stop.store(true);
    if (worker_->thread.joinable()) worker_->thread.join();
    worker_.reset();
    ++run_;  // what it posted on its way out no longer counts
    updateEnabled();
}

void AtlasDock::clearAtlas() {
    redrawTimer_->stop();
    atlas_ = {};
    heat_ = {};
    layout_ = {};
    model_.reset();
    done_ = 0;
    picture_ = {};
    progress_->setRange(0, 1);
    progress_->setValue(0);
    summary_->clear();
    view_->update();
}

void AtlasDock::pointArrived(quint64 run, std::size_t index, const analysis::AtlasPoint& point) {
    if (run != run_ || index >= atlas_.points.size()) return;
    atlas_.points[index] = point;
    ++done_;
    // The bar and the picture follow on the timer: a progress bar repaints at once on each
    // new value, which for hundreds of points a second would hold up the GUI thread.
    if (!redrawTimer_->isActive()) redrawTimer_->start();
    emit pointFinished(index);
}

void AtlasDock::runEnded(quint64 run, const std::shared_ptr<analysis::StabilityAtlas>& result) {
    if (run != run_ || !worker_) return;
    if (worker_->thread.joinable()) worker_->thread.join();  // it has nothing left to do
    worker_.reset();
    if (!result->error.empty()) {
        summary_->setText(tr("Not computed: %1").arg(QString::fromStdString(result->error)));
        atlas_.error = result->error;
    } else {
        atlas_ = *result;  // the table as the atlas finished it
        done_ = atlas_.computed;
        progress_->setValue(static_cast<int>(done_));
        std::size_t solved = 0, stable = 0;
        for (const auto& p : atlas_.points) {
            solved += p.solved();
            stable += p.solved() && p.unstableModes == 0;
        }
        summary_->setText(tr("%1 of %2 postures in %3 s on %4 threads%5: %6 equilibrated, %7 "
                             "of them stable")
                              .arg(atlas_.computed)
                              .arg(atlas_.points.size())
                              .arg(number(atlas_.seconds, 3))
                              .arg(atlas_.threads)
                              .arg(atlas_.stopped ? tr(" (stopped)") : QString())
                              .arg(solved)
                              .arg(stable));
    }
    redrawTimer_->stop();
    redraw();
    updateEnabled();
    emit finished();
}

void AtlasDock::redraw() {
    if (!model_ || atlas_.points.empty()) {
        heat_ = {};
        layout_ = {};
        picture_ = {};
        view_->update();
        return;
    }
    progress_->setValue(static_cast<int>(done_));
    heat_ = render::atlasHeatMap(atlas_, *model_);
    const qreal dpr = view_->devicePixelRatioF();
    const int w = static_cast<int>(std::lround(view_->width() * dpr));
    const int h = static_cast<int>(std::lround(view_->height() * dpr));
    const render::Image image = render::drawHeatMap(heat_.map, w, h);
    layout_ = render::layoutHeatMap(heat_.map, w, h);
    if (image.empty()) {
        picture_ = {};
    } else {
        picture_ = QImage(image.pixels.data(), image.width, image.height, image.width * 4,
                          QImage::Format_RGBA8888)
                       .copy();
        picture_.setDevicePixelRatio(dpr);
    }
    view_->update();
}

QPointF AtlasDock::cellCentre(std::size_t index) const {
    if (!layout_.valid) return {-1, -1};
    const qreal dpr = picture_.isNull() ? 1.0 : picture_.devicePixelRatio();
    for (std::size_t k = 0; k < heat_.points.size(); ++k)
        if (heat_.points[k] == index) return QPointF(layout_.centreX(k), layout_.centreY(k)) / dpr;
    return {-1, -1};
}

long AtlasDock::pointAt(const QPointF& pos) const {
    const qreal dpr = picture_.isNull() ? 1.0 : picture_.devicePixelRatio();
    const long k = layout_.cellAt(pos.x() * dpr, pos.y() * dpr);
    if (k < 0 || static_cast<std::size_t>(k) >= heat_.points.size()) return -1;
    return static_cast<long>(heat_.points[k]);
}

QString AtlasDock::postureLabel(std::size_t index) const {
    QStringList parts;
    if (index >= atlas_.points.size()) return {};
    const analysis::AtlasPoint& p = atlas_.points[index];
    for (std::size_t a = 0; a < atlas_.axes.size() && a < p.posture.size(); ++a) {
        const bool rotation = isRotation(atlas_.axes[a].dof);
        parts << QStringLiteral("%1 = %2%3")
                     .arg(QString::fromStdString(atlas_.axes[a].dof))
                     .arg(number(rotation ? p.posture[a] / kDegree : p.posture[a]))
                     .arg(rotation ? QStringLiteral("°") : QStringLiteral(" m"));
    }
    return parts.join(QStringLiteral(", "));
}

QStringList AtlasDock::settingsOf(std::size_t index) const {
    QStringList settings;
    if (index >= atlas_.points.size()) return settings;
    const analysis::AtlasPoint& p = atlas_.points[index];
    // Radians to the last bit, so the Document holds the atlas's posture exactly.
    for (std::size_t a = 0; a < atlas_.axes.size() && a < p.posture.size(); ++a)
        settings << QStringLiteral("%1=%2")
                        .arg(QString::fromStdString(atlas_.axes[a].dof))
                        .arg(QString::number(p.posture[a], 'g', 17));
    return settings;
}

QString AtlasDock::describe(std::size_t index) const {
    if (index >= atlas_.points.size()) return {};
    const analysis::AtlasPoint& p = atlas_.points[index];
    const QString where = postureLabel(index);
    if (!p.computed)
        return tr("%1: not computed%2")
            .arg(where, isComputing() ? tr(" yet") : tr(" (stopped before it)"));
    if (!p.solved())  // F6's sentence, which starts with its verdict ("Infeasible: ...")
        return tr("%1: %2").arg(where, p.message.empty()
                                           ? QString::fromLatin1(analysis::toString(p.status))
                                           : QString::fromStdString(p.message));
    const QString modes = p.unstableModes == 0   ? tr("stable")
                          : p.unstableModes == 1 ? tr("1 unstable mode")
                                                 : tr("%1 unstable modes").arg(p.unstableModes);
    return tr("%1: f = %2, max Re(λ) = %3 1/s, %4")
        .arg(where, number(p.f), number(p.maxRealPart, 4), modes);
}

void AtlasDock::hovered(const QPointF& pos) {
    const long i = pointAt(pos);
    if (i < 0) {
        QToolTip::hideText();
        return;
    }
    const QString text = describe(static_cast<std::size_t>(i));
    cellLabel_->setText(text);
    QToolTip::showText(view_->mapToGlobal(pos.toPoint()), text, view_);
}

void AtlasDock::clicked(const QPointF& pos) {
    const long i = pointAt(pos);
    if (i < 0) return;
    const auto index = static_cast<std::size_t>(i);
    if (!atlas_.points[index].computed) {
        cellLabel_->setText(describe(index));
        return;
    }
    cellLabel_->setText(tr("%1: moved there and equilibrated (F6)").arg(postureLabel(index)));
    emit postureChosen(settingsOf(index), tr("Atlas Posture %1").arg(postureLabel(index)));
}

}  // namespace sinew::gui
