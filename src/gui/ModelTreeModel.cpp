#include "ModelTreeModel.h"

#include <QFont>
#include <QGuiApplication>
#include <QPalette>
#include <functional>

#include "ElementValue.h"
#include "session/ModelSession.h"
#include "sinew/io/Document.h"
#include "sinew/io/ElementPath.h"
#include "sinew/model/DocumentEdits.h"
#include "sinew/model/FeedbackPath.h"

namespace sinew::gui {

namespace {
constexpr int kDisplayLength = 200;  // characters of a value the tree shows

// <Synapse Type="treevalue">: its Name is the PATH of the source it reads, edited with a
// drop-down of the model's sources instead of renamed.
bool isFeedbackSynapse(const tinyxml2::XMLElement* e) {
    const char* type = io::attribute(e, "Type");
    return io::equalsIgnoreCase(e->Name(), "Synapse") && type &&
           io::equalsIgnoreCase(type, "treevalue");
}

// The short form of a path ("dof:link1rz.position") when it names a source of the model,
// else the path as written.
QString shortFormOf(const model::Model* m, const std::string& path) {
    if (m)
        if (const auto signal = model::resolveFeedbackPath(*m, path, nullptr))
            return QString::fromStdString(model::shortPath(*m, *signal));
    return QString::fromStdString(path);
}
}  // namespace

struct ModelTreeModel::Node {
    // Read for display only: the session keeps the live Document's elements in place
    // (DocumentSync) and says when elements are removed (structureChanged). Edits name the
    // element by its io::ElementPath instead, resolved inside the edit.
    const tinyxml2::XMLElement* element = nullptr;
    Node* parent = nullptr;
    int row = 0;
    std::vector<std::unique_ptr<Node>> children;
    // What the view shows, cached (painting asks often) and compared after an edit to
    // signal exactly what changed.
    ElementValue value;
    QString attributes;
    QString label;       // "RigidBody [link1]"
    bool named = false;  // has a Name attribute (so it can be renamed)
    bool feedback = false;  // a treevalue synapse: its Name is a source's PATH
    bool shape = false;     // a perturbation's ShapeParameters: its type is a drop-down
};

ModelTreeModel::ModelTreeModel(ModelSession* session, QObject* parent)
    : QAbstractItemModel(parent), session_(session), root_(std::make_unique<Node>()) {
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        beginResetModel();
        rebuild();
        endResetModel();
    });
    connect(session_, &ModelSession::structureChanged, this, [this] {
        beginResetModel();
        rebuild();
        endResetModel();
    });
    connect(session_, &ModelSession::documentChanged, this, [this](bool) {
        if (matchesDocument()) {  // (a structural change has reset the tree already)
            refreshValues(root_.get());
        } else {
            beginResetModel();
            rebuild();
            endResetModel();
        }
    });
    rebuild();
}

ModelTreeModel::~ModelTreeModel() = default;

void ModelTreeModel::rebuild() {
    root_ = std::make_unique<Node>();
    const io::Document* doc = session_->document();
    if (!doc || !doc->root()) return;
    std::function<void(Node*, const tinyxml2::XMLElement*)> add =
        [&](Node* parent, const tinyxml2::XMLElement* e) {
            auto n = std::make_unique<Node>();
            n->element = e;
            n->parent = parent;
            n->row = static_cast<int>(parent->children.size());
            n->value = elementValue(e, session_->model());
            n->attributes = attributesText(e);
            n->label = elementLabel(e);
            n->named = io::attribute(e, "Name") != nullptr;
            n->feedback = isFeedbackSynapse(e);
            n->shape = isPerturbationShape(e);
            Node* raw = n.get();
            parent->children.push_back(std::move(n));
            for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) add(raw, c);
        };
    add(root_.get(), doc->root());
}

bool ModelTreeModel::matchesDocument() const {
    const io::Document* doc = session_->document();
    const tinyxml2::XMLElement* top = doc ? doc->root() : nullptr;
    if (root_->children.size() != (top ? 1u : 0u)) return false;
    if (!top) return true;
    // Same elements (the very same nodes) in the same places.
    std::function<bool(const Node*, const tinyxml2::XMLElement*)> same = [&](const Node* n,
                                                                            const tinyxml2::XMLElement* e) {
        if (n->element != e) return false;
        std::size_t i = 0;
        for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement(), ++i)
            if (i >= n->children.size() || !same(n->children[i].get(), c)) return false;
        return i == n->children.size();
    };
    return same(root_->children[0].get(), top);
}

void ModelTreeModel::refreshValues(Node* n) {
    if (n->element) {
        ElementValue value = elementValue(n->element, session_->model());
        QString attributes = attributesText(n->element);
        QString label = elementLabel(n->element);
        if (value.text != n->value.text || value.kind != n->value.kind ||
            value.choices != n->value.choices || attributes != n->attributes || label != n->label) {
            n->value = std::move(value);
            n->attributes = std::move(attributes);
            n->label = std::move(label);
            n->named = io::attribute(n->element, "Name") != nullptr;
            n->feedback = isFeedbackSynapse(n->element);
            n->shape = isPerturbationShape(n->element);
            emit dataChanged(indexOf(n, ElementColumn), indexOf(n, AttributesColumn));
        }
    }
    for (auto& c : n->children) refreshValues(c.get());
}

ModelTreeModel::Node* ModelTreeModel::node(const QModelIndex& index) const {
    return index.isValid() ? static_cast<Node*>(index.internalPointer()) : root_.get();
}

QModelIndex ModelTreeModel::indexOf(const Node* n, int column) const {
    if (!n || n == root_.get()) return {};
    return createIndex(n->row, column, const_cast<Node*>(n));
}

QModelIndex ModelTreeModel::index(int row, int column, const QModelIndex& parent) const {
    const Node* p = node(parent);
    if (row < 0 || row >= static_cast<int>(p->children.size()) || column < 0 ||
        column >= ColumnCount)
        return {};
    return createIndex(row, column, p->children[row].get());
}

QModelIndex ModelTreeModel::parent(const QModelIndex& child) const {
    if (!child.isValid()) return {};
    return indexOf(node(child)->parent);
}

int ModelTreeModel::rowCount(const QModelIndex& parent) const {
    if (parent.isValid() && parent.column() != 0) return 0;
    return static_cast<int>(node(parent)->children.size());
}

int ModelTreeModel::columnCount(const QModelIndex&) const { return ColumnCount; }

QVariant ModelTreeModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
    switch (section) {
        case ElementColumn: return tr("Element");
        case ValueColumn: return tr("Value");
        case AttributesColumn: return tr("Attributes");
    }
    return {};
}

const tinyxml2::XMLElement* ModelTreeModel::element(const QModelIndex& index) const {
    return index.isValid() ? node(index)->element : nullptr;
}

QVariant ModelTreeModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid()) return {};
    const Node* n = node(index);
    const tinyxml2::XMLElement* e = n->element;
    switch (role) {
        case PathRole: return QString::fromStdString(io::pathOf(e));
        case TagRole: return QString::fromUtf8(e->Name());
        case NameRole: return QString::fromStdString(io::nameOf(e));
        default: break;
    }
    const ElementValue& v = n->value;
    switch (index.column()) {
        case ElementColumn:
            if (role == Qt::DisplayRole) return n->label;
            if (role == Qt::EditRole)
                return n->feedback ? shortFormOf(session_->model(), io::nameOf(e))
                       : n->shape  ? shapeType(e)
                                   : QString::fromStdString(io::nameOf(e));
            if (role == ChoicesRole && n->shape) return shapeChoices(e);
            if (role == ChoicesRole && n->feedback && session_->model()) {
                QStringList sources;
                for (const auto& s : model::feedbackSources(*session_->model()))
                    sources << QString::fromStdString(s);
                return sources;
            }
            if (role == Qt::ToolTipRole) {
                QString tip = QString::fromStdString(io::pathOf(e));
                if (n->feedback)
                    tip += tr("\nfeedback from %1 (F2 or double-click: choose another source)")
                               .arg(shortFormOf(session_->model(), io::nameOf(e)));
                if (n->shape)
                    tip +=
                        tr("\nthe shape of time (F2 or double-click: choose another shape "
                           "or a spline)");
                if (e->GetLineNum() > 0) tip += tr("\nline %1").arg(e->GetLineNum());
                return tip;
            }
            if (role == Qt::FontRole && !io::nameOf(e).empty()) {
                QFont f;
                f.setBold(true);
                return f;
            }
            break;
        case ValueColumn:
            if (v.kind == ValueKind::Boolean) {
                if (role == Qt::CheckStateRole) {
                    const QString t = v.text.toLower();
                    return (t == QLatin1String("true") || t == QLatin1String("1")) ? Qt::Checked
                                                                                   : Qt::Unchecked;
                }
                return {};
            }
            if (role == Qt::EditRole) return v.text;
            if (role == Qt::DisplayRole)  // long data (control points, samples) shortened
                return v.text.size() > kDisplayLength ? v.text.left(kDisplayLength) + QStringLiteral(" …")
                                                      : v.text;
            if (role == Qt::ToolTipRole && n->feedback)
                return tr("gain delay: %1 (neuron output per unit of the source, then seconds)")
                    .arg(v.text);
            if (role == Qt::ToolTipRole && n->shape) {
                const auto words = model::shapeRowMeaning(shapeType(e).toStdString());
                return tr("rows of %1, %2, %3; they add up (double-click: edit them as a table)")
                    .arg(QString::fromStdString(words[0]), QString::fromStdString(words[1]),
                         QString::fromStdString(words[2]));
            }
            if (role == Qt::ToolTipRole && v.kind != ValueKind::None)
                return v.text.size() > 10 * kDisplayLength ? v.text.left(10 * kDisplayLength) + QStringLiteral(" …")
                                                           : QString::fromStdString(io::textOf(e)).trimmed();
            if (role == ChoicesRole) return v.choices;
            break;
        case AttributesColumn:
            if (role == Qt::DisplayRole || role == Qt::EditRole) return n->attributes;
            if (role == Qt::ForegroundRole)
                return QGuiApplication::palette().brush(QPalette::Disabled, QPalette::Text);
            break;
    }
    return {};
}

Qt::ItemFlags ModelTreeModel::flags(const QModelIndex& index) const {
    if (!index.isValid()) return Qt::NoItemFlags;
    Qt::ItemFlags f = Qt::ItemIsEnabled | Qt::ItemIsSelectable;
    if (index.column() == ValueColumn) {
        const ElementValue& v = node(index)->value;
        if (v.kind == ValueKind::Boolean) f |= Qt::ItemIsUserCheckable;
        else if (v.kind != ValueKind::None) f |= Qt::ItemIsEditable;
    } else if (index.column() == ElementColumn) {
        // From the cache: while the model is about to be reset (a file replaced by another)
        // the view still asks for flags, and the old elements are gone.
        if (node(index)->named || node(index)->shape) f |= Qt::ItemIsEditable;  // rename
    } else if (index.column() == AttributesColumn) {
        f |= Qt::ItemIsEditable;
    }
    return f;
}

bool ModelTreeModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (!index.isValid()) return false;
    if (index.column() == ElementColumn && role == Qt::EditRole)
        return node(index)->feedback ? setSource(index, value.toString())
               : node(index)->shape  ? setShapeType(index, value.toString())
                                     : rename(index, value.toString());
    if (index.column() == AttributesColumn && role == Qt::EditRole)
        return commitAttributes(index, value.toString());
    if (index.column() != ValueColumn) return false;
    if (role == Qt::CheckStateRole)
        return commit(index, value.toInt() == Qt::Checked ? QStringLiteral("true")
                                                          : QStringLiteral("false"));
    if (role == Qt::EditRole) return commit(index, value.toString());
    return false;
}

bool ModelTreeModel::commit(const QModelIndex& index, const QString& text) {
    Node* n = node(index);
    const tinyxml2::XMLElement* e = n->element;
    if (text.simplified() == simplifiedText(e)) return true;  // keeps multi-line layouts
    // "Set EquilibrationType", "Set Mass of link1": the tag and the nearest named owner.
    QString label = tr("Set %1").arg(QString::fromUtf8(e->Name()));
    for (const tinyxml2::XMLNode* p = e; p && p->ToElement(); p = p->Parent()) {
        const std::string name = io::nameOf(p->ToElement());
        if (!name.empty()) {
            label = p == e ? tr("Set %1 %2").arg(QString::fromUtf8(e->Name()),
                                                 QString::fromStdString(name))
                           : tr("Set %1 of %2").arg(QString::fromUtf8(e->Name()),
                                                    QString::fromStdString(name));
            break;
        }
    }
    const std::string newText = text.trimmed().toStdString();
    const io::ElementPath path = io::ElementPath::of(e);
    // A value that does not compile is refused by the session (ModelSession::editRefused).
    std::string why;
    const bool ok = session_->applyEdit(
        label, [&](io::Document& doc) { return model::setElementText(doc, path, newText, &why); });
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    return ok;
}

bool ModelTreeModel::rename(const QModelIndex& index, const QString& name) {
    const tinyxml2::XMLElement* e = node(index)->element;
    const std::string newName = name.trimmed().toStdString();
    const std::string old = io::nameOf(e);
    if (newName == old) return true;
    const QString label = tr("Rename %1 %2 to %3")
                              .arg(QString::fromUtf8(e->Name()), QString::fromStdString(old),
                                   QString::fromStdString(newName));
    std::string why;
    const io::ElementPath path = io::ElementPath::of(e);
    const bool ok = session_->applyEdit(
        label, [&](io::Document& doc) { return model::renameElement(doc, path, newName, &why); });
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    return ok;
}

bool ModelTreeModel::setSource(const QModelIndex& index, const QString& path) {
    const tinyxml2::XMLElement* e = node(index)->element;
    const std::string newPath = path.trimmed().toStdString();
    const std::string old = io::nameOf(e);
    // The same source in another spelling is no change (a tree path stays as written).
    if (newPath == old || (session_->model() && shortFormOf(session_->model(), old) ==
                                                    shortFormOf(session_->model(), newPath)))
        return true;
    const auto* neuron = e->Parent() ? e->Parent()->ToElement() : nullptr;
    const QString label = tr("Set Synapse source of %1 to %2")
                              .arg(QString::fromStdString(neuron ? io::nameOf(neuron) : ""),
                                   QString::fromStdString(newPath));
    // An unknown PATH does not compile: the session refuses it with the closest names.
    std::string why;
    const io::ElementPath synapse = io::ElementPath::of(e);
    const bool ok = session_->applyEdit(label, [&](io::Document& doc) {
        return model::setFeedbackSource(doc, synapse, newPath, &why);
    });
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    return ok;
}

bool ModelTreeModel::commitAttributes(const QModelIndex& index, const QString& text) {
    Node* n = node(index);
    const tinyxml2::XMLElement* e = n->element;
    if (text.simplified() == n->attributes.simplified()) return true;
    const std::string owner = io::nameOf(e);
    const QString label = owner.empty() ? tr("Set attributes of %1").arg(QString::fromUtf8(e->Name()))
                                        : tr("Set attributes of %1 %2")
                                              .arg(QString::fromUtf8(e->Name()), QString::fromStdString(owner));
    std::string why;
    const std::string newText = text.toStdString();
    const io::ElementPath path = io::ElementPath::of(e);
    const bool ok = session_->applyEdit(label, [&](io::Document& doc) {
        return model::setAttributesFromText(doc, path, newText, &why);
    });
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    return ok;
}

QStringList ModelTreeModel::shapeChoices(const tinyxml2::XMLElement* shape) const {
    const auto* p = shape->Parent() ? shape->Parent()->ToElement() : nullptr;
    const char* type = p ? io::attribute(p, "Type") : nullptr;
    // A jump cannot move a DOF (it would need an infinite acceleration).
    const bool motion = type && io::equalsIgnoreCase(type, "Motion");
    QStringList out;
    if (!motion) out << QStringLiteral("SquarePulse");
    out << QStringLiteral("GaussianPulse") << QStringLiteral("SineWave")
        << QStringLiteral("RampAndHold");
    // The file's splines (amplitude against time), compiled or not.
    if (const io::Document* doc = session_->document(); doc && doc->root())
        for (const auto* f : io::children(doc->root(), "Functions"))
            for (const auto* sp : io::children(f, "Spline"))
                if (!io::nameOf(sp).empty()) out << QString::fromStdString(io::nameOf(sp));
    return out;
}

bool ModelTreeModel::setShapeType(const QModelIndex& index, const QString& type) {
    const tinyxml2::XMLElement* e = node(index)->element;
    if (type.trimmed() == shapeType(e)) return true;
    const auto* p = e->Parent()->ToElement();
    const std::string perturbation = io::nameOf(p);
    int k = 0;
    for (const auto* s = e->PreviousSiblingElement(); s; s = s->PreviousSiblingElement())
        k += io::equalsIgnoreCase(s->Name(), "ShapeParameters");
    const QString label = tr("Set shape %1 of %2 to %3")
                              .arg(k + 1)
                              .arg(QString::fromStdString(perturbation), type.trimmed());
    std::string why;
    const std::string newType = type.trimmed().toStdString();
    // A type the perturbation cannot take (unknown, a jump for a Motion) does not compile:
    // the session refuses it with the compiler's words.
    const bool ok = session_->applyEdit(label, [&](io::Document& doc) {
        return model::setPerturbationShape(doc, perturbation, k, newType, &why);
    });
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    return ok;
}

QModelIndex ModelTreeModel::indexForPath(const QString& path) const {
    const std::string wanted = path.toStdString();
    std::function<const Node*(const Node*)> find = [&](const Node* n) -> const Node* {
        if (n->element && io::equalsIgnoreCase(io::pathOf(n->element), wanted)) return n;
        for (const auto& c : n->children)
            if (const Node* hit = find(c.get())) return hit;
        return nullptr;
    };
    return indexOf(find(root_.get()));
}

QModelIndex ModelTreeModel::indexForObject(const QString& name) const {
    if (name.isEmpty()) return {};
    const std::string wanted = name.toStdString();
    std::function<const Node*(const Node*)> find = [&](const Node* n) -> const Node* {
        if (n->element &&
            (io::equalsIgnoreCase(n->element->Name(), "RigidBody") ||
             io::equalsIgnoreCase(n->element->Name(), "Muscle")) &&
            io::equalsIgnoreCase(io::nameOf(n->element), wanted))
            return n;
        for (const auto& c : n->children)
            if (const Node* hit = find(c.get())) return hit;
        return nullptr;
    };
    return indexOf(find(root_.get()));
}

QString ModelTreeModel::objectAt(const QModelIndex& index) const {
    for (const Node* n = index.isValid() ? node(index) : nullptr; n && n->element; n = n->parent)
        if (io::equalsIgnoreCase(n->element->Name(), "RigidBody") ||
            io::equalsIgnoreCase(n->element->Name(), "Muscle"))
            return QString::fromStdString(io::nameOf(n->element));
    return {};
}

}  // namespace sinew::gui
