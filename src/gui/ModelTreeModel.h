#pragma once
// The Document's element tree as a Qt item model: column 0 the tag and Name (editing it
// renames the element and every reference to it; for a feedback synapse, whose Name is the
// PATH of its source, a drop-down of the model's sources instead; for a perturbation's
// ShapeParameters, a drop-down of its shape types and the file's splines), column 1 the value
// (editable: text, a check box for booleans, a drop-down for enumerations), column 2 the other
// attributes (editable as the text shows them, `Parent="link1" Type="Rotation"`). Edits go through
// ModelSession::applyEdit, so they are compiled first (refused with the diagnostic when the
// Document would not compile) and undoable.
#include <QAbstractItemModel>
#include <memory>
#include <vector>

#include <tinyxml2.h>

namespace sinew::gui {

class ModelSession;

class ModelTreeModel : public QAbstractItemModel {
    Q_OBJECT
public:
    enum Column { ElementColumn, ValueColumn, AttributesColumn, ColumnCount };
    enum Role {
        ChoicesRole = Qt::UserRole + 1,  // QStringList for a drop-down (a value, a feedback
                                         // synapse's source), else empty
        PathRole,                        // "NeuromechanicFile/Bodies/RigidBody[link1]"
        TagRole,                         // "RigidBody"
        NameRole,                        // the Name attribute, "" when none
    };

    explicit ModelTreeModel(ModelSession* session, QObject* parent = nullptr);
    ~ModelTreeModel() override;

    QModelIndex index(int row, int column, const QModelIndex& parent = {}) const override;
    QModelIndex parent(const QModelIndex& child) const override;
    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

    const tinyxml2::XMLElement* element(const QModelIndex& index) const;
    // The element at an element path as io::pathOf spells it (case-insensitive), or invalid.
    QModelIndex indexForPath(const QString& path) const;
    // The RigidBody or Muscle element with this name, or invalid.
    QModelIndex indexForObject(const QString& name) const;
    // The body or muscle an index belongs to (itself or an ancestor), "" when none.
    QString objectAt(const QModelIndex& index) const;

private:
    struct Node;
    void rebuild();
    void refreshValues(Node* node);
    // True when the nodes still point at the live Document's elements, in the same places.
    bool matchesDocument() const;
    Node* node(const QModelIndex& index) const;
    QModelIndex indexOf(const Node* n, int column = 0) const;
    bool commit(const QModelIndex& index, const QString& text);
    bool rename(const QModelIndex& index, const QString& name);
    // A feedback synapse's PATH (its Name), not a rename: nothing refers to it.
    bool setSource(const QModelIndex& index, const QString& path);
    bool commitAttributes(const QModelIndex& index, const QString& text);
    // A perturbation's ShapeParameters: the types it may take, and a new one.
    QStringList shapeChoices(const tinyxml2::XMLElement* shape) const;
    bool setShapeType(const QModelIndex& index, const QString& type);

    ModelSession* session_;
    std::unique_ptr<Node> root_;  // an invisible root holding the NeuromechanicFile node
};

}  // namespace sinew::gui
