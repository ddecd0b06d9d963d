#include "ModelBuilder.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QKeySequence>
#include <QLineEdit>
#include <QMenu>
#include <QModelIndex>
#include <QWidget>
#include <cmath>
#include <limits>

#include "ElementDialog.h"
#include "ElementValue.h"
#include "session/ModelSession.h"
#include "ModelTreeDock.h"
#include "ModelTreeModel.h"
#include "ShapeRowsDialog.h"
#include "ViewportWidget.h"
#include "sinew/io/Document.h"
#include "sinew/io/ElementPath.h"
#include "sinew/model/FeedbackPath.h"

namespace sinew::gui {

namespace {

bool is(const tinyxml2::XMLElement* e, const char* tag) {
    return e && io::equalsIgnoreCase(e->Name(), tag);
}

// The nearest element with this tag, itself or an ancestor.
const tinyxml2::XMLElement* enclosing(const tinyxml2::XMLElement* e, const char* tag) {
    for (const tinyxml2::XMLNode* n = e; n && n->ToElement(); n = n->Parent())
        if (is(n->ToElement(), tag)) return n->ToElement();
    return nullptr;
}

QStringList bodyNames(const model::Model* m, bool ground) {
    QStringList names;
    if (ground) names << QStringLiteral("ground");
    if (m)
        for (const auto& b : m->bodies) names << QString::fromStdString(b.name);
    return names;
}

model::Vector3 vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// A perturbation shape's place among its perturbation's shapes (0 for the first).
int shapeIndex(const tinyxml2::XMLElement* shape) {
    int k = 0;
    for (const auto* s = shape->PreviousSiblingElement(); s; s = s->PreviousSiblingElement())
        k += is(s, "ShapeParameters");
    return k;
}

bool isShape(const tinyxml2::XMLElement* e) {
    return is(e, "ShapeParameters") && e->Parent() && is(e->Parent()->ToElement(), "Perturbation");
}

// "base -0.03 0 0; link1 0 0.12 0": points, each a body and three numbers; none when the
// text is not that.
std::optional<std::vector<model::PathPointSpec>> parsePath(const QString& text) {
    std::vector<model::PathPointSpec> out;
    for (const QString& part : text.split(';', Qt::SkipEmptyParts)) {
        const QStringList words = part.simplified().split(' ');
        if (part.trimmed().isEmpty()) continue;
        std::vector<double> xyz;
        if (words.size() != 4 || !parseNumbers(words.mid(1).join(' '), 3, xyz)) return std::nullopt;
        out.push_back({words[0].toStdString(), vec3(xyz)});
    }
    return out;
}

}  // namespace

ModelBuilder::ModelBuilder(ModelSession* session, ModelTreeDock* tree, ViewportWidget* view,
                           QWidget* window)
    : QObject(window), session_(session), tree_(tree), view_(view), window_(window) {
    auto action = [&](const char* name, const QString& text, const QString& tip, auto slot) {
        auto* a = new QAction(text, window);
        a->setObjectName(QString::fromLatin1(name));
        a->setToolTip(tip);
        a->setStatusTip(tip);
        connect(a, &QAction::triggered, this, slot);
        adds_ << a;
        return a;
    };
    action("AddBody", tr("&Body…"),
           tr("A rigid body attached to another (or to ground), with a joint"),
           &ModelBuilder::addBodyDialog);
    action("AddDof", tr("&Degree of Freedom…"), tr("A rotation or translation of a body"),
           &ModelBuilder::addDofDialog);
    action("AddMuscle", tr("&Muscle…"),
           tr("A Zajac muscle with its motor neuron; its path points are placed by clicking on "
              "bodies"),
           &ModelBuilder::addMuscleDialog);
    addPathPoint_ =
        action("AddPathPoint", tr("&Path Point"),
               tr("One more point of the selected muscle, placed by clicking on a body"),
               &ModelBuilder::addPathPointToSelected);
    action("AddNeuron", tr("&Neuron…"), tr("A motor neuron with the tutorial's settings"),
           &ModelBuilder::addNeuronDialog);
    addFeedback_ = action("AddFeedbackSynapse", tr("&Feedback Synapse…"),
                          tr("Feedback onto a neuron: gain × (a joint angle or velocity, a "
                             "muscle's length, force or activation, a neuron's output, delay "
                             "seconds ago)"),
                          &ModelBuilder::addFeedbackSynapseDialog);
    addPerturbation_ = action(
        "AddPerturbation", tr("Pe&rturbation…"),
        tr("A push or pull at a point of a body, a moment on a body, or the prescribed motion "
           "of a locked DOF (a moving platform), following a shape of time"),
        &ModelBuilder::addPerturbationDialog);
    delete_ = new QAction(tr("&Delete"), window);
    delete_->setObjectName(QStringLiteral("Delete"));
    delete_->setShortcut(QKeySequence::Delete);
    // The key where the selection is (the tree, the view), not in every table of the window.
    delete_->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    tree_->addAction(delete_);
    view_->addAction(delete_);
    delete_->setToolTip(
        tr("Delete the body, DOF, muscle (with its motor neuron), path point, neuron, curve, "
           "perturbation or shape selected in the model tree"));
    connect(delete_, &QAction::triggered, this, &ModelBuilder::deleteSelected);

    connect(view_, &ViewportWidget::pointPlaced, this, &ModelBuilder::pointPlaced);
    connect(view_, &ViewportWidget::placementKey, this, &ModelBuilder::placementKey);
    connect(view_, &ViewportWidget::pathPointDragged, this,
            [this](const QString& muscle, int index, const Eigen::Vector3d& global, int drag) {
                movePathPoint(muscle, index, global, drag);
            });
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        cancelPlacement();
        updateActions();
    });
    connect(tree_, &ModelTreeDock::currentElementChanged, this, &ModelBuilder::updateActions);
    connect(tree_, &ModelTreeDock::shapeRowsRequested, this, [this](const QModelIndex& index) {
        editShapeRowsDialog(tree_->treeModel()->element(index));
    });
    connect(tree_, &ModelTreeDock::contextMenuRequested, this,
            [this](const QModelIndex& index, const QPoint& at) {
                QMenu* menu = contextMenu(index, tree_);
                menu->setAttribute(Qt::WA_DeleteOnClose);
                menu->popup(at);
            });
    updateActions();
}

// ---------------------------------------------------------------------------------------
// The edits

bool ModelBuilder::apply(const QString& label,
                         const std::function<bool(io::Document&, std::string*)>& edit,
                         const QString& mergeKey) {
    std::string why;
    const bool ok = session_->applyEdit(
        label, [&](io::Document& doc) { return edit(doc, &why); }, nullptr, mergeKey);
    // A refusal of the edit itself (a name taken, ...); a compile failure the session said.
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    return ok;
}

bool ModelBuilder::addBody(const model::BodySpec& body, const std::optional<model::DofSpec>& dof) {
    return apply(tr("Add Body %1").arg(QString::fromStdString(body.name)),
                 [&](io::Document& doc, std::string* why) {
                     if (!model::addBody(doc, body, why)) return false;
                     return !dof || model::addDof(doc, body.name, *dof, why) != nullptr;
                 });
}

bool ModelBuilder::addDof(const QString& body, const model::DofSpec& dof) {
    return apply(tr("Add Degree of Freedom %1").arg(QString::fromStdString(dof.name)),
                 [&](io::Document& doc, std::string* why) {
                     return model::addDof(doc, body.toStdString(), dof, why) != nullptr;
                 });
}

bool ModelBuilder::addNeuron(const model::NeuronSpec& neuron) {
    return apply(tr("Add Neuron %1").arg(QString::fromStdString(neuron.name)),
                 [&](io::Document& doc, std::string* why) {
                     return model::addNeuron(doc, neuron, why) != nullptr;
                 });
}

bool ModelBuilder::addFeedbackSynapse(const QString& neuron,
                                      const model::FeedbackSynapseSpec& synapse) {
    return apply(tr("Add Synapse %1 to %2").arg(QString::fromStdString(synapse.path), neuron),
                 [&](io::Document& doc, std::string* why) {
                     return model::addFeedbackSynapse(doc, neuron.toStdString(), synapse, why) !=
                            nullptr;
                 });
}

bool ModelBuilder::addPerturbation(const model::PerturbationSpec& perturbation) {
    const QString path =
        QStringLiteral("NeuromechanicFile/Environment/Perturbations/Perturbation[%1]")
            .arg(QString::fromStdString(perturbation.name));
    const bool ok = apply(tr("Add Perturbation %1").arg(QString::fromStdString(perturbation.name)),
                          [&](io::Document& doc, std::string* why) {
                              return model::addPerturbation(doc, perturbation, why) != nullptr;
                          });
    if (ok) tree_->selectPath(path);
    return ok;
}

bool ModelBuilder::setShapeRows(const QString& perturbation, int index,
                                const std::vector<model::ShapeRow>& rows) {
    return apply(tr("Set rows of shape %1 of %2").arg(index + 1).arg(perturbation),
                 [&](io::Document& doc, std::string* why) {
                     return model::setPerturbationRows(doc, perturbation.toStdString(), index, rows,
                                                       why);
                 });
}

bool ModelBuilder::addShape(const QString& perturbation) {
    // A copy of the last shape: a valid start the user then edits (its type, its rows).
    const io::Document* doc = session_->document();
    if (!doc) return false;
    const tinyxml2::XMLElement* p = nullptr;
    for (const auto* env : io::children(doc->root(), "Environment"))
        for (const auto* list : io::children(env, "Perturbations"))
            for (const auto* q : io::children(list, "Perturbation"))
                if (io::equalsIgnoreCase(io::nameOf(q), perturbation.toStdString())) p = q;
    const auto shapes =
        p ? io::children(p, "ShapeParameters") : std::vector<const tinyxml2::XMLElement*>{};
    const std::string type =
        shapes.empty() ? std::string("GaussianPulse") : shapeType(shapes.back()).toStdString();
    std::vector<model::ShapeRow> rows =
        shapes.empty() ? std::vector<model::ShapeRow>{} : model::shapeRows(shapes.back());
    if (rows.size() > 1) rows.resize(1);
    if (rows.empty()) rows.push_back({1, 0.1, 1});
    return apply(tr("Add shape to %1").arg(perturbation), [&](io::Document& d, std::string* why) {
        return model::addPerturbationShape(d, perturbation.toStdString(), type, rows, why) !=
               nullptr;
    });
}

bool ModelBuilder::setEqWrench(const QString& perturbation, const model::Vector3& wrench) {
    return apply(tr("Set EqWrench of %1").arg(perturbation),
                 [&](io::Document& doc, std::string* why) {
                     return model::setPerturbationVector(doc, perturbation.toStdString(),
                                                         "EqWrench", wrench, why);
                 });
}

bool ModelBuilder::addMuscle(const model::MuscleSpec& muscle) {
    const bool ok = apply(tr("Add Muscle %1").arg(QString::fromStdString(muscle.name)),
                          [&](io::Document& doc, std::string* why) {
                              return model::addMuscle(doc, muscle, why) != nullptr;
                          });
    if (ok) tree_->selectObject(QString::fromStdString(muscle.name));
    return ok;
}

bool ModelBuilder::remove(const tinyxml2::XMLElement* element) {
    if (!deletable(element)) return false;
    const tinyxml2::XMLElement* e = element;
    QString label =
        tr("Delete %1 %2").arg(QString::fromUtf8(e->Name()), QString::fromStdString(io::nameOf(e)));
    if (is(e, "Perturbation")) {
        const std::string name = io::nameOf(e);
        return apply(label, [name](io::Document& doc, std::string* why) {
            return model::removePerturbation(doc, name, why);
        });
    }
    if (isShape(e)) {
        const std::string name = io::nameOf(e->Parent()->ToElement());
        const int k = shapeIndex(e);
        return apply(tr("Delete shape %1 of %2").arg(k + 1).arg(QString::fromStdString(name)),
                     [name, k](io::Document& doc, std::string* why) {
                         return model::removePerturbationShape(doc, name, k, why);
                     });
    }
    if (is(e, "Point")) {
        int k = 1;
        for (auto* p = e->PreviousSiblingElement(); p; p = p->PreviousSiblingElement())
            k += is(p, "Point");
        label = tr("Delete path point %1 of %2")
                    .arg(k)
                    .arg(QString::fromStdString(io::nameOf(enclosing(e, "Muscle"))));
    }
    // By its path, resolved inside the edit: no write through the pointer the view gave.
    const io::ElementPath path = io::ElementPath::of(e);
    return apply(label.trimmed(), [path](io::Document& doc, std::string* why) {
        return model::removeElement(doc, path, why);
    });
}

std::optional<model::Vector3> ModelBuilder::toBody(const QString& body,
                                                   const Eigen::Vector3d& global) const {
    if (body.compare(QStringLiteral("ground"), Qt::CaseInsensitive) == 0)
        return model::Vector3{global.x(), global.y(), global.z()};
    for (const auto& b : session_->snapshot().bodies)
        if (QString::fromStdString(b.name).compare(body, Qt::CaseInsensitive) == 0) {
            const Eigen::Vector3d local = b.rotation.transpose() * (global - b.origin);
            // Rounded to a tenth of a millimetre: what a click can mean, and what reads well.
            auto round = [](double v) { return std::round(v * 1e4) / 1e4 + 0.0; };
            return model::Vector3{round(local.x()), round(local.y()), round(local.z())};
        }
    return std::nullopt;
}

bool ModelBuilder::movePathPoint(const QString& muscle, int index, const Eigen::Vector3d& global,
                                 int drag) {
    const model::Model* m = session_->model();
    const int mu = m ? m->findMuscle(muscle.toStdString()) : -1;
    if (mu < 0 || index < 0 || index >= static_cast<int>(m->muscles[mu].path.size())) return false;
    const int body = m->muscles[mu].path[index].body;
    const QString bodyName = body == model::kGround ? QStringLiteral("ground")
                                                    : QString::fromStdString(m->bodies[body].name);
    const std::optional<model::Vector3> local = toBody(bodyName, global);
    if (!local) return false;
    const model::PathPointSpec point{bodyName.toStdString(), *local};
    const std::string name = m->muscles[mu].name;
    return apply(
        tr("Move path point %1 of %2").arg(index + 1).arg(muscle),
        [&](io::Document& doc, std::string* why) {
            return model::setPathPoint(doc, name, index, point, why);
        },
        QStringLiteral("point:%1:%2:%3").arg(muscle).arg(index).arg(drag));
}

int ModelBuilder::bestInsertion(const std::vector<Eigen::Vector3d>& path,
                                const Eigen::Vector3d& point) {
    const int n = static_cast<int>(path.size());
    if (n == 0) return 0;
    int best = n;
    double added = (point - path.back()).norm();  // at the end
    if ((point - path.front()).norm() < added) added = (point - path.front()).norm(), best = 0;
    for (int i = 0; i + 1 < n; ++i) {
        const double a = (point - path[i]).norm() + (point - path[i + 1]).norm() -
                         (path[i + 1] - path[i]).norm();
        if (a < added) added = a, best = i + 1;
    }
    return best;
}

// ---------------------------------------------------------------------------------------
// Placing points in the view

void ModelBuilder::startMuscle(const model::MuscleSpec& muscle) {
    cancelPlacement();
    if (!session_->hasModel()) return;
    mode_ = Mode::Muscle;
    pending_ = muscle;
    pending_.path.clear();
    placed_.clear();
    view_->beginPlacement({});
    updatePrompt();
}

void ModelBuilder::startPathPoint(const QString& muscle) {
    cancelPlacement();
    if (!session_->model() || session_->model()->findMuscle(muscle.toStdString()) < 0) return;
    mode_ = Mode::PathPoint;
    target_ = muscle;
    view_->beginPlacement({});
    updatePrompt();
}

void ModelBuilder::cancelPlacement() {
    if (mode_ == Mode::None) return;
    mode_ = Mode::None;
    placed_.clear();
    pending_.path.clear();
    view_->endPlacement();
}

void ModelBuilder::updatePrompt() {
    const QString name = QString::fromStdString(pending_.name);
    QString text;
    if (mode_ == Mode::PathPoint) {
        text = tr("Click on a body to add a path point to %1 (it goes where it lengthens the path "
                  "least). "
                  "Esc cancels.")
                   .arg(target_);
    } else if (mode_ == Mode::Muscle) {
        const int n = static_cast<int>(pending_.path.size());
        text = n == 0   ? tr("Click on the body where %1 starts. Esc cancels.").arg(name)
               : n == 1 ? tr("Point 1 on %1. Click on the body of its next point. Backspace "
                             "removes the last point, "
                             "Esc cancels.")
                              .arg(QString::fromStdString(pending_.path.back().body))
                        : tr("%1 points. Enter adds %2; click for more points; Backspace removes "
                             "the last, Esc "
                             "cancels.")
                              .arg(n)
                              .arg(name);
    }
    view_->setPlacementPrompt(text);
}

void ModelBuilder::pointPlaced(const QString& body, const Eigen::Vector3d& global) {
    const std::optional<model::Vector3> local = toBody(body, global);
    if (!local || mode_ == Mode::None) return;
    if (mode_ == Mode::Muscle) {
        pending_.path.push_back({body.toStdString(), *local});
        placed_.push_back(global);
        view_->setMarkers(placed_, true);
        updatePrompt();
        return;
    }
    // One point more for an existing muscle: where it lengthens the path least.
    std::vector<Eigen::Vector3d> path;
    for (const auto& m : session_->snapshot().muscles)
        if (QString::fromStdString(m.name).compare(target_, Qt::CaseInsensitive) == 0)
            path = m.path;
    const int index = bestInsertion(path, global);
    const std::string muscle = target_.toStdString();
    const model::PathPointSpec point{body.toStdString(), *local};
    const QString name = target_;
    cancelPlacement();
    apply(tr("Add path point to %1").arg(name), [&](io::Document& doc, std::string* why) {
        return model::insertPathPoint(doc, muscle, index, point, why);
    });
    tree_->selectObject(name);
}

void ModelBuilder::placementKey(int key) {
    if (key == Qt::Key_Escape) {
        cancelPlacement();
        return;
    }
    if (mode_ != Mode::Muscle) return;
    if (key == Qt::Key_Backspace && !pending_.path.empty()) {
        pending_.path.pop_back();
        placed_.pop_back();
        view_->setMarkers(placed_, true);
        updatePrompt();
        return;
    }
    if (key == Qt::Key_Return) {
        if (pending_.path.size() < 2) {
            view_->setPlacementPrompt(
                tr("A muscle needs at least two path points: click on a body. Esc cancels."));
            return;
        }
        const model::MuscleSpec spec = pending_;
        cancelPlacement();
        addMuscle(spec);
    }
}

// ---------------------------------------------------------------------------------------
// Selection, menus and dialogs

const tinyxml2::XMLElement* ModelBuilder::selectedElement() const {
    return tree_->currentElement();
}

QString ModelBuilder::selectedBody() const {
    const auto* b = enclosing(selectedElement(), "RigidBody");
    return b ? QString::fromStdString(io::nameOf(b)) : QString();
}

QString ModelBuilder::selectedMuscle() const {
    const auto* m = enclosing(selectedElement(), "Muscle");
    return m ? QString::fromStdString(io::nameOf(m)) : QString();
}

bool ModelBuilder::deletable(const tinyxml2::XMLElement* e) const {
    if (!e || !session_->hasModel()) return false;
    for (const char* tag :
         {"RigidBody", "DegreeOfFreedom", "Muscle", "Neuron", "Spline", "Synapse", "Perturbation"})
        if (is(e, tag)) return true;
    return (is(e, "Point") && enclosing(e, "MusclePath")) || isShape(e);
}

void ModelBuilder::updateActions() {
    const bool model = session_->hasModel();
    for (QAction* a : adds_) a->setEnabled(model);
    addPathPoint_->setEnabled(model && !selectedMuscle().isEmpty());
    addFeedback_->setEnabled(model && session_->model() && !session_->model()->neurons.empty());
    const tinyxml2::XMLElement* e = selectedElement();
    delete_->setEnabled(deletable(e));
    delete_->setText(
        !deletable(e) ? tr("&Delete")
        : isShape(e)  ? tr("&Delete Shape %1 of %2")
                           .arg(shapeIndex(e) + 1)
                           .arg(QString::fromStdString(io::nameOf(e->Parent()->ToElement())))
                     : tr("&Delete %1 %2")
                           .arg(QString::fromUtf8(e->Name()), QString::fromStdString(io::nameOf(e)))
                           .trimmed());
}

QMenu* ModelBuilder::contextMenu(const QModelIndex& index, QWidget* parent) {
    auto* menu = new QMenu(parent);
    const auto* e = tree_->treeModel()->element(index);
    const QString body =
        e ? QString::fromStdString(io::nameOf(enclosing(e, "RigidBody"))) : QString();
    const QString muscle =
        e ? QString::fromStdString(io::nameOf(enclosing(e, "Muscle"))) : QString();
    auto add = [&](const QString& text, auto slot) {
        connect(menu->addAction(text), &QAction::triggered, this, slot);
    };
    if (is(e, "Bodies") || !body.isEmpty()) {
        add(body.isEmpty() ? tr("Add Body…") : tr("Add Body Attached to %1…").arg(body),
            [this, body] {
                tree_->selectObject(body);
                addBodyDialog();
            });
    }
    if (!body.isEmpty())
        add(tr("Add Degree of Freedom to %1…").arg(body), [this, body] {
            tree_->selectObject(body);
            addDofDialog();
        });
    if (is(e, "Muscles") || !muscle.isEmpty())
        add(tr("Add Muscle…"), &ModelBuilder::addMuscleDialog);
    if (!muscle.isEmpty())
        add(tr("Add Path Point to %1 (click a body)").arg(muscle),
            [this, muscle] { startPathPoint(muscle); });
    if (is(e, "Neurons") || enclosing(e, "Neuron"))
        add(tr("Add Neuron…"), &ModelBuilder::addNeuronDialog);
    if (const auto* n = enclosing(e, "Neuron"))
        add(tr("Add Feedback Synapse to %1…").arg(QString::fromStdString(io::nameOf(n))),
            &ModelBuilder::addFeedbackSynapseDialog);
    if (is(e, "Environment") || is(e, "Perturbations") || enclosing(e, "Perturbation"))
        add(tr("Add Perturbation…"), &ModelBuilder::addPerturbationDialog);
    if (const auto* p = enclosing(e, "Perturbation")) {
        const QString name = QString::fromStdString(io::nameOf(p));
        add(tr("Add Shape to %1").arg(name), [this, name] { addShape(name); });
        const char* type = io::attribute(p, "Type");
        if (type && !io::equalsIgnoreCase(type, "Motion") && !io::firstChild(p, "EqWrench"))
            add(tr("Add EqWrench to %1 (0 0 0, then edit it)").arg(name), [this, name] {
                setEqWrench(name, {0, 0, 0});
            });
    }
    if (isShape(e))
        add(tr("Edit Rows of Shape %1…").arg(shapeIndex(e) + 1),
            [this, e] { editShapeRowsDialog(e); });
    if (deletable(e)) {
        if (!menu->isEmpty()) menu->addSeparator();
        QString what = QStringLiteral("%1 %2")
                           .arg(QString::fromUtf8(e->Name()), QString::fromStdString(io::nameOf(e)))
                           .trimmed();
        if (is(e, "Muscle")) what += tr(" (and its motor neuron)");
        if (isShape(e))
            what = tr("Shape %1 of %2")
                       .arg(shapeIndex(e) + 1)
                       .arg(QString::fromStdString(io::nameOf(e->Parent()->ToElement())));
        add(tr("Delete %1").arg(what), [this, e] { remove(e); });
    }
    if (menu->isEmpty()) menu->addAction(tr("(nothing to add or delete here)"))->setEnabled(false);
    return menu;
}

void ModelBuilder::addBodyDialog() {
    const model::Model* m = session_->model();
    const io::Document* doc = session_->document();
    if (!m || !doc) return;
    const QString parent = selectedBody().isEmpty()
                               ? (m->bodies.empty() ? QStringLiteral("ground")
                                                    : QString::fromStdString(m->bodies.back().name))
                               : selectedBody();
    // At the parent's tip when it is a link of the tutorial's kind (twice its centre of mass).
    Eigen::Vector3d tip = Eigen::Vector3d::Zero();
    if (const int p = m->findBody(parent.toStdString()); p >= 0)
        tip = 2 * m->bodies[p].centerOfMass;
    model::BodySpec spec;
    spec.name = model::freeName(*doc, "RigidBody", "link" + std::to_string(m->bodies.size()));
    ElementDialog d(tr("Add Body"),
                    tr("A rigid body attached to another body (or to ground). The defaults are "
                       "the tutorial's link: 0.24 m long along +Y, 0.1676 kg."),
                    window_);
    d.addText("name", tr("Name:"), QString::fromStdString(spec.name));
    d.addChoice("parent", tr("Parent:"), bodyNames(m, true), parent);
    d.addNumbers("location", tr("FrameLocation (m):"), {tip.x(), tip.y(), tip.z()},
                 tr("Where the body's frame sits, in its parent's frame"));
    d.addNumbers("mass", tr("Mass (kg):"), {spec.mass});
    d.addNumbers("com", tr("CenterOfMass (m):"),
                 {spec.centerOfMass.begin(), spec.centerOfMass.end()});
    d.addNumbers("inertia", tr("Inertia (kg m²):"), {spec.inertia.begin(), spec.inertia.end()},
                 tr("Ixx Iyy Izz Ixy Iyz Ixz about the centre of mass"));
    d.addCheck("joint", tr("with a rotation about Z (an unlocked DOF)"), true);
    if (d.exec() != QDialog::Accepted) return;
    spec.name = d.text("name").toStdString();
    spec.parent = d.text("parent").toStdString();
    spec.frameLocation = vec3(d.numbers("location"));
    spec.mass = d.numbers("mass")[0];
    spec.centerOfMass = vec3(d.numbers("com"));
    const auto in = d.numbers("inertia");
    std::copy(in.begin(), in.end(), spec.inertia.begin());
    std::optional<model::DofSpec> dof;
    if (d.checked("joint")) {
        dof = model::DofSpec{};
        dof->name = model::freeName(*doc, "DegreeOfFreedom", spec.name + "rz");
    }
    if (addBody(spec, dof)) tree_->selectObject(QString::fromStdString(spec.name));
}

void ModelBuilder::addDofDialog() {
    const model::Model* m = session_->model();
    const io::Document* doc = session_->document();
    if (!m || !doc || m->bodies.empty()) return;
    const QString body =
        selectedBody().isEmpty() ? QString::fromStdString(m->bodies.back().name) : selectedBody();
    ElementDialog d(tr("Add Degree of Freedom"),
                    tr("A rotation or translation of a body along an axis, after its "
                       "other DOFs."),
                    window_);
    d.addChoice("body", tr("Body:"), bodyNames(m, false), body);
    d.addText("name", tr("Name:"),
              QString::fromStdString(
                  model::freeName(*doc, "DegreeOfFreedom", body.toStdString() + "rz")));
    d.addChoice("type", tr("Type:"), {QStringLiteral("Rotation"), QStringLiteral("Translation")},
                QStringLiteral("Rotation"));
    d.addNumbers("axis", tr("Axis:"), {0, 0, 1});
    d.addCheck("locked", tr("Locked"), false);
    if (d.exec() != QDialog::Accepted) return;
    model::DofSpec spec;
    spec.name = d.text("name").toStdString();
    spec.rotation = d.text("type") == QLatin1String("Rotation");
    spec.axis = vec3(d.numbers("axis"));
    spec.locked = d.checked("locked");
    addDof(d.text("body"), spec);
}

void ModelBuilder::addNeuronDialog() {
    const io::Document* doc = session_->document();
    if (!doc) return;
    ElementDialog d(
        tr("Add Neuron"),
        tr("A motor neuron with the tutorial's settings: EqCCost 0, EqBounds 0.01 0.95, "
           "OutputBounds 0 1, a constant synapse of 0.11."),
        window_);
    d.addText("name", tr("Name:"),
              QString::fromStdString(model::freeName(*doc, "Neuron", "Neuron")));
    if (d.exec() != QDialog::Accepted) return;
    model::NeuronSpec spec;
    spec.name = d.text("name").toStdString();
    addNeuron(spec);
}

void ModelBuilder::addFeedbackSynapseDialog() {
    const model::Model* m = session_->model();
    if (!m || m->neurons.empty()) return;
    QStringList neurons, sources;
    for (const auto& n : m->neurons) neurons << QString::fromStdString(n.name);
    for (const auto& s : model::feedbackSources(*m)) sources << QString::fromStdString(s);
    const auto* selected = enclosing(selectedElement(), "Neuron");
    ElementDialog d(tr("Add Feedback Synapse"),
                    tr("The neuron's input gains GAIN × (the source, DELAY seconds ago), added "
                       "to its other synapses; the output saturates into its OutputBounds. "
                       "Before t = 0 the source holds its initial value."),
                    window_);
    d.addChoice("neuron", tr("Neuron:"), neurons,
                selected ? QString::fromStdString(io::nameOf(selected)) : neurons.front());
    d.addChoice("source", tr("Source:"), sources, sources.value(0),
                tr("A DOF's position or velocity, a muscle's length, velocity, normalised fibre "
                   "length, force or activation, or another neuron's output"));
    d.addNumbers("gain", tr("Gain:"), {0},
                 tr("Neuron output per unit of the source (rad, m, N, …)"));
    d.addNumbers("delay", tr("Delay (s):"), {0.05}, tr("Physiological delays are 0.05 to 0.15 s"));
    if (d.exec() != QDialog::Accepted) return;
    model::FeedbackSynapseSpec spec;
    spec.path = d.text("source").toStdString();
    spec.gain = d.numbers("gain")[0];
    spec.delay = d.numbers("delay")[0];
    addFeedbackSynapse(d.text("neuron"), spec);
}

void ModelBuilder::addPerturbationDialog() {
    const model::Model* m = session_->model();
    const io::Document* doc = session_->document();
    if (!m || !doc || m->bodies.empty()) return;
    const QString body =
        selectedBody().isEmpty() ? QString::fromStdString(m->bodies.back().name) : selectedBody();
    QStringList locked, shapes{QStringLiteral("SquarePulse"), QStringLiteral("GaussianPulse"),
                               QStringLiteral("SineWave"), QStringLiteral("RampAndHold")};
    for (const auto& ref : m->dofOrder())
        if (m->dof(ref).locked) locked << QString::fromStdString(m->dof(ref).name);
    for (const auto& sp : m->splines) shapes << QString::fromStdString(sp.name);
    Eigen::Vector3d tip = Eigen::Vector3d::Zero();  // a link's tip: twice its centre of mass
    if (const int b = m->findBody(body.toStdString()); b >= 0) tip = 2 * m->bodies[b].centerOfMass;
    ElementDialog d(
        tr("Add Perturbation"),
        tr("A Force at a point of a body, a Moment on a body, or the Motion of a locked DOF (a "
           "moving platform), following a shape of time. Its load is EqWrench + shape(t) × "
           "direction; a Motion's DOF is at its State + shape(t). The defaults: a 1 N push "
           "along global +x for 0.1 s from t = 0.5 s at the tip of %1.")
            .arg(body),
        window_);
    d.addText("name", tr("Name:"),
              QString::fromStdString(model::freeName(*doc, "Perturbation", "push")));
    d.addChoice("type", tr("Type:"),
                {QStringLiteral("Force"), QStringLiteral("Moment"), QStringLiteral("Motion")},
                QStringLiteral("Force"));
    d.addChoice("body", tr("Acts on:"), bodyNames(m, false), body,
                tr("Force: the body the point is fixed in; Moment: the body it turns (also the "
                   "frame of its direction)"));
    d.addChoice("frame", tr("Frame (Force):"), bodyNames(m, true), QStringLiteral("ground"),
                tr("The frame a Force's direction is in: ground keeps it as the body turns"));
    d.addNumbers("direction", tr("Direction:"), {1, 0, 0},
                 tr("Force, Moment: normalised; in the frame"));
    d.addNumbers("point", tr("Point (m):"), {tip.x(), tip.y(), tip.z()},
                 tr("Force: where it acts, in the body's frame"));
    d.addChoice("dof", tr("DOF moved (Motion):"), locked, locked.value(0),
                tr("A locked DOF, such as a base's translation (a moving platform)"));
    d.addChoice("shape", tr("Shape:"), shapes, QStringLiteral("SquarePulse"),
                tr("A shape of time, or a spline's name (amplitude against time). A Motion "
                   "cannot be a SquarePulse (a jump)"));
    d.addNumbers("row", tr("Row:"), {0.5, 0.1, 1},
                 tr("SquarePulse, RampAndHold: start (s), duration (s), amplitude; "
                    "GaussianPulse: centre (s), standard deviation (s), amplitude; SineWave: "
                    "frequency (Hz), phase (rad), amplitude; a spline: delay (s), time scale, "
                    "gain. More rows: double-click the shape's value in the model tree"));
    if (d.exec() != QDialog::Accepted) return;
    model::PerturbationSpec spec;
    spec.name = d.text("name").toStdString();
    spec.type = d.text("type").toStdString();
    if (spec.type == "Motion") {
        spec.dof = d.text("dof").toStdString();
    } else if (spec.type == "Moment") {
        spec.parent = d.text("body").toStdString();
    } else {
        spec.parent = d.text("frame").toStdString();
        spec.pointBody = d.text("body").toStdString();
        spec.point = vec3(d.numbers("point"));
    }
    spec.direction = vec3(d.numbers("direction"));
    spec.shape = d.text("shape").toStdString();
    spec.rows = {vec3(d.numbers("row"))};
    addPerturbation(spec);
}

void ModelBuilder::editShapeRowsDialog(const tinyxml2::XMLElement* shape) {
    if (!isShape(shape) || !session_->hasModel()) return;
    const QString perturbation = QString::fromStdString(io::nameOf(shape->Parent()->ToElement()));
    const int index = shapeIndex(shape);
    const QString type = shapeType(shape);
    ShapeRowsDialog d(tr("Rows of %1's shape %2 (%3)").arg(perturbation).arg(index + 1).arg(type),
                      type, model::shapeRows(shape), window_);
    if (d.exec() != QDialog::Accepted) return;
    const std::vector<model::ShapeRow> rows = d.rows();
    if (rows == model::shapeRows(shape)) return;  // (the shape is still the live one: modal)
    setShapeRows(perturbation, index, rows);
}

void ModelBuilder::addMuscleDialog() {
    const io::Document* doc = session_->document();
    if (!doc) return;
    model::MuscleSpec spec;
    spec.name = model::freeName(*doc, "Muscle", "Muscle");
    ElementDialog d(tr("Add Muscle"),
                    tr("A Zajac muscle, driven by its own motor neuron (made with the tutorial's "
                       "settings when the "
                       "file has none of that name), with the file's force curves (or the "
                       "tutorial's). After OK, "
                       "click on bodies in the 3-D view to place its path points; Enter adds it."),
                    window_);
    QLineEdit* name = d.addText("name", tr("Name:"), QString::fromStdString(spec.name));
    QLineEdit* neuron = d.addText("neuron", tr("MotorNeuron:"),
                                  QString::fromStdString(model::motorNeuronName(spec.name)));
    connect(name, &QLineEdit::textEdited, neuron, [neuron](const QString& n) {
        neuron->setText(QString::fromStdString(model::motorNeuronName(n.trimmed().toStdString())));
    });
    d.addNumbers("maxForce", tr("MaxForce (N):"), {spec.maxForce});
    d.addNumbers("optimal", tr("OptimalFiberLength (m):"), {spec.optimalFiberLength});
    d.addNumbers("slack", tr("TendonSlackLength (m):"), {spec.tendonSlackLength});
    d.addText("path", tr("Path (or click):"), QString(),
              tr("Empty: click on bodies in the 3-D view after OK. Or type the points, each `body "
                 "x y z` in "
                 "that body's frame, separated by ';'"))
        ->setPlaceholderText(tr("empty: click on bodies; or base -0.03 0 0; link1 0 0.12 0"));
    d.setRule("path", [](const QString& text) {
        return text.isEmpty() || parsePath(text)
                   ? QString()
                   : tr("Path: write each point as body x y z, separated by ';' "
                        "(e.g. base -0.03 0 0; link1 0 0.12 0), or leave it empty and "
                        "click on bodies.");
    });
    if (d.exec() != QDialog::Accepted) return;
    spec.name = d.text("name").toStdString();
    spec.neuron = d.text("neuron").toStdString();
    spec.maxForce = d.numbers("maxForce")[0];
    spec.optimalFiberLength = d.numbers("optimal")[0];
    spec.tendonSlackLength = d.numbers("slack")[0];
    std::string why;
    io::Document probe;  // the name checks before the clicks, not after them
    probe.copyFrom(*doc);
    if (!model::addMuscle(probe, spec, &why)) {
        session_->refuseEdit(tr("Add Muscle %1").arg(QString::fromStdString(spec.name)),
                             QString::fromStdString(why));
        return;
    }
    if (const auto typed = parsePath(d.text("path")); typed && !typed->empty()) {
        spec.path = *typed;
        addMuscle(spec);
        return;
    }
    startMuscle(spec);
}

void ModelBuilder::addPathPointToSelected() {
    const QString muscle = selectedMuscle();
    if (!muscle.isEmpty()) startPathPoint(muscle);
}

void ModelBuilder::deleteSelected() { remove(selectedElement()); }

}  // namespace sinew::gui
