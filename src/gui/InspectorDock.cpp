#include "InspectorDock.h"

#include <QHeaderView>
#include <QLabel>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>
#include <numbers>

#include "session/ModelSession.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/io/Document.h"

namespace sinew::gui {

namespace {

constexpr double kDegree = std::numbers::pi / 180;

QString number(double v, int digits = 4) {
    if (!std::isfinite(v)) return QStringLiteral("—");
    return QString::number(v, 'g', digits);
}

QString vector(const Eigen::Vector3d& v) {
    return QStringLiteral("%1  %2  %3").arg(number(v.x()), number(v.y()), number(v.z()));
}

}  // namespace

InspectorDock::InspectorDock(ModelSession* session, QWidget* parent)
    : QDockWidget(tr("Inspector"), parent), session_(session) {
    setObjectName(QStringLiteral("InspectorDock"));
    auto* box = new QWidget(this);
    auto* layout = new QVBoxLayout(box);
    layout->setContentsMargins(4, 4, 4, 4);
    title_ = new QLabel(box);
    title_->setObjectName(QStringLiteral("InspectorTitle"));
    title_->setWordWrap(true);
    title_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(title_);
    table_ = new QTreeWidget(box);
    table_->setObjectName(QStringLiteral("InspectorTable"));
    table_->setColumnCount(2);
    table_->setHeaderLabels({tr("Quantity"), tr("Value")});
    table_->setRootIsDecorated(true);
    table_->setUniformRowHeights(true);
    table_->setAlternatingRowColors(true);
    table_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    table_->header()->setStretchLastSection(true);
    layout->addWidget(table_, 1);
    setWidget(box);

    connect(session_, &ModelSession::modelReplaced, this, [this] { setObject({}); });
    connect(session_, &ModelSession::simulationRebuilt, this, [this] {
        probeStale_ = true;
        rebuild();  // an edit may have renamed or removed the object
    });
    connect(session_, &ModelSession::stateChanged, this, &InspectorDock::refresh);
    rebuild();
}

InspectorDock::~InspectorDock() = default;

void InspectorDock::showEvent(QShowEvent* event) {
    QDockWidget::showEvent(event);
    refresh();
}

void InspectorDock::setObject(const QString& name) {
    if (name == object_) return;
    object_ = name;
    rebuild();
}

QTreeWidgetItem* InspectorDock::row(const QString& quantity, QTreeWidgetItem* parent) {
    auto* item = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(table_);
    item->setText(0, quantity);
    item->setData(0, Qt::UserRole, quantity);
    return item;
}

void InspectorDock::set(const QString& quantity, const QString& text) {
    const auto hits = table_->findItems(quantity, Qt::MatchExactly | Qt::MatchRecursive, 0);
    if (!hits.isEmpty() && hits.front()->text(1) != text) hits.front()->setText(1, text);
}

QString InspectorDock::value(const QString& quantity) const {
    const auto hits = table_->findItems(quantity, Qt::MatchExactly | Qt::MatchRecursive, 0);
    return hits.isEmpty() ? QString() : hits.front()->text(1);
}

void InspectorDock::rebuild() {
    table_->clear();
    body_ = muscle_ = -1;
    const model::Model* m = session_->model();
    const std::string name = object_.toStdString();
    if (m && !name.empty()) {
        muscle_ = m->findMuscle(name);
        if (muscle_ < 0) body_ = m->findBody(name);
    }
    if (muscle_ >= 0) {
        const model::Muscle& mu = m->muscles[muscle_];
        title_->setText(
            tr("<b>Muscle %1</b><br>motor neuron %2, MaxForce %3 N")
                .arg(QString::fromStdString(mu.name).toHtmlEscaped(),
                     mu.neuron >= 0
                         ? QString::fromStdString(m->neurons[mu.neuron].name).toHtmlEscaped()
                         : tr("(none)"),
                     number(mu.params.maxForce)));
        for (const char* q :
             {QT_TR_NOOP("Force (N)"), QT_TR_NOOP("Activation"), QT_TR_NOOP("Length L_M (m)"),
              QT_TR_NOOP("Velocity (m/s)"), QT_TR_NOOP("L_F/L_F0"), QT_TR_NOOP("afl"),
              QT_TR_NOOP("pfl"), QT_TR_NOOP("fv")})
            row(tr(q));
        QTreeWidgetItem* arms = row(tr("Moment arms (m)"));
        for (const auto& ref : m->dofOrder())
            if (!m->dof(ref).locked)
                row(tr("Moment arm about %1").arg(QString::fromStdString(m->dof(ref).name)), arms)
                    ->setToolTip(0, tr("-dL_M/dq: positive when the muscle's tension turns the DOF "
                                       "positively"));
        arms->setExpanded(true);
    } else if (body_ >= 0) {
        const model::RigidBody& b = m->bodies[body_];
        title_->setText(
            tr("<b>Body %1</b><br>parent %2, mass %3 kg")
                .arg(QString::fromStdString(b.name).toHtmlEscaped(),
                     b.parent >= 0
                         ? QString::fromStdString(m->bodies[b.parent].name).toHtmlEscaped()
                         : QStringLiteral("ground"),
                     number(b.mass)));
        row(tr("Origin (m, global)"));
        row(tr("Centre of mass (m, global)"));
        QTreeWidgetItem* dofs = row(tr("Degrees of freedom"));
        for (const auto& d : b.dofs) {
            const QString n = QString::fromStdString(d.name);
            row(tr("%1 position").arg(n), dofs);
            row(tr("%1 velocity").arg(n), dofs);
        }
        dofs->setExpanded(true);
    } else {
        title_->setText(
            m ? tr("Select a body or a muscle (in the view or the model tree) to see its "
                   "live values.")
              : tr("No model open."));
    }
    refresh();
}

const dynamics::Simulation* InspectorDock::stateSource() {
    if (const dynamics::Simulation* sim = session_->simulation()) return sim;
    // A run has the Simulation: a probe of the same Model, put in the state shown.
    const model::Model* m = session_->model();
    if (!m) return nullptr;
    if (probeStale_ || !probe_) {
        try {
            probe_ = std::make_unique<dynamics::Simulation>(*m);
        } catch (const std::exception&) {
            probe_.reset();
        }
        probeStale_ = false;
    }
    if (!probe_) return nullptr;
    const auto& q = session_->positions();
    const auto& u = session_->velocities();
    if (static_cast<int>(q.size()) != probe_->dofCount() || u.size() != q.size()) return nullptr;
    for (int i = 0; i < probe_->dofCount(); ++i) {
        probe_->setPosition(i, q[i]);
        probe_->setVelocity(i, u[i]);
    }
    probe_->setTime(session_->time());
    return probe_.get();
}

void InspectorDock::refresh() {
    if (!isVisible() || (muscle_ < 0 && body_ < 0)) return;
    const model::Model* m = session_->model();
    const dynamics::Snapshot& snap = session_->snapshot();
    if (!m) return;
    if (muscle_ >= 0) {
        const dynamics::Simulation* sim = stateSource();
        if (!sim || muscle_ >= sim->muscleCount()) return;
        const dynamics::MuscleState ms = sim->muscleState(muscle_);
        set(tr("Force (N)"), number(ms.force));
        set(tr("Activation"), number(ms.activation));
        set(tr("Length L_M (m)"), number(ms.length, 5));
        set(tr("Velocity (m/s)"), number(ms.velocity));
        set(tr("L_F/L_F0"), number(ms.normalizedFiberLength));
        set(tr("afl"), number(ms.afl));
        set(tr("pfl"), number(ms.pfl));
        set(tr("fv"), number(ms.fv));
        const std::vector<int> free = sim->unlockedDofs();
        for (std::size_t i = 0;
             i < free.size() && static_cast<Eigen::Index>(i) < ms.momentArms.size(); ++i)
            set(tr("Moment arm about %1").arg(QString::fromStdString(sim->dofName(free[i]))),
                number(ms.momentArms[static_cast<Eigen::Index>(i)]));
        return;
    }
    if (body_ < static_cast<int>(snap.bodies.size())) {
        set(tr("Origin (m, global)"), vector(snap.bodies[body_].origin));
        set(tr("Centre of mass (m, global)"), vector(snap.bodies[body_].centerOfMass));
    }
    const auto order = m->dofOrder();
    const auto& q = session_->positions();
    const auto& u = session_->velocities();
    for (std::size_t i = 0; i < order.size(); ++i) {
        if (order[i].body != body_ || i >= q.size()) continue;
        const model::DegreeOfFreedom& d = m->dof(order[i]);
        const QString n = QString::fromStdString(d.name);
        const bool rotation = d.type == model::DofType::Rotation;
        const double scale = rotation ? 1 / kDegree : 1;
        set(tr("%1 position").arg(n),
            QStringLiteral("%1 %2%3").arg(number(q[i] * scale),
                                          rotation ? QStringLiteral("°") : QStringLiteral("m"),
                                          d.locked ? tr(" (locked)") : QString()));
        if (i < u.size())
            set(tr("%1 velocity").arg(n),
                QStringLiteral("%1 %2").arg(number(u[i] * scale), rotation
                                                                      ? QStringLiteral("°/s")
                                                                      : QStringLiteral("m/s")));
    }
}

}  // namespace sinew::gui
