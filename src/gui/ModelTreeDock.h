#pragma once
// The model tree dock: a search box over a tree view of the Document. Selecting a body or a
// muscle (or anything inside one) reports its name, so the 3-D view can highlight it; the
// view's picks select it here.
#include <QDockWidget>
#include <QStringList>
#include <vector>

class QLineEdit;
namespace tinyxml2 {
class XMLElement;
}
class QSortFilterProxyModel;
class QTreeView;

namespace sinew::gui {

class ModelSession;
class ModelTreeModel;

class ModelTreeDock : public QDockWidget {
    Q_OBJECT
public:
    explicit ModelTreeDock(ModelSession* session, QWidget* parent = nullptr);

    ModelTreeModel* treeModel() const { return model_; }
    QSortFilterProxyModel* proxyModel() const { return proxy_; }
    QTreeView* view() const { return view_; }
    QLineEdit* searchBox() const { return search_; }

    // Selects the RigidBody or Muscle element of that name ("" clears the selection).
    void selectObject(const QString& name);
    // Selects (and reveals) the element at an io::pathOf path; false when there is none.
    bool selectPath(const QString& path);
    // The element of the current row (of the live Document), null for none.
    const tinyxml2::XMLElement* currentElement() const;

signals:
    // The body or muscle the current selection belongs to, "" for none.
    void objectSelected(const QString& name);
    void currentElementChanged();
    // A right click on a row (a source-model index, invalid on empty space).
    void contextMenuRequested(const QModelIndex& sourceIndex, const QPoint& globalPosition);
    // F2 or a double-click on a perturbation shape's rows (a source-model index): they are
    // edited as a table (ModelBuilder's dialog).
    void shapeRowsRequested(const QModelIndex& sourceIndex);

private:
    // Widens the Element column to its contents (never narrower than the user made it),
    // and the Value column up to a third of the view, once the rows shown changed.
    void fitColumns();
    void scheduleFit();
    void filterChanged(const QString& text);
    void select(const QModelIndex& sourceIndex);
    void saveExpansion();
    void restoreExpansion();

    ModelSession* session_;
    ModelTreeModel* model_;
    QSortFilterProxyModel* proxy_;
    QTreeView* view_;
    QLineEdit* search_;
    QString lastObject_;
    bool fitScheduled_ = false;
    // Expanded rows (as row chains in the source model) across a model reset.
    std::vector<std::vector<int>> expanded_;
    std::vector<int> current_;
};

}  // namespace sinew::gui
