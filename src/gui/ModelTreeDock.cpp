#include "ModelTreeDock.h"

#include <QHeaderView>
#include <QLineEdit>
#include <QSortFilterProxyModel>
#include <QTimer>
#include <QTreeView>
#include <QVBoxLayout>
#include <algorithm>
#include <functional>

#include "session/ModelSession.h"
#include "ModelTreeModel.h"
#include "ValueDelegate.h"

namespace sinew::gui {

namespace {

std::vector<int> rowChain(QModelIndex i) {
    std::vector<int> rows;
    for (; i.isValid(); i = i.parent()) rows.insert(rows.begin(), i.row());
    return rows;
}

QModelIndex fromRowChain(const QAbstractItemModel* m, const std::vector<int>& rows) {
    QModelIndex i;
    for (int r : rows) {
        i = m->index(r, 0, i);
        if (!i.isValid()) return {};
    }
    return i;
}

// Renaming (the Element column) only on purpose: F2 or a programmatic edit(), never a
// double click (which expands and collapses, as in every tree) or a click on the selection.
// A feedback synapse's source (a drop-down; the row has no children to expand) opens on a
// double click too.
// A perturbation's shape rows are a table of three numbers each: a dialog (onShapeRows), not
// a line of text.
class ElementTreeView : public QTreeView {
public:
    using QTreeView::QTreeView;
    std::function<void(const QModelIndex&)> onShapeRows;

protected:
    bool edit(const QModelIndex& index, EditTrigger trigger, QEvent* event) override {
        if (index.column() == ModelTreeModel::ValueColumn && onShapeRows &&
            (trigger == DoubleClicked || trigger == EditKeyPressed || trigger == AllEditTriggers) &&
            index.data(ModelTreeModel::TagRole)
                    .toString()
                    .compare(QLatin1String("ShapeParameters"), Qt::CaseInsensitive) == 0 &&
            index.parent()
                    .data(ModelTreeModel::TagRole)
                    .toString()
                    .compare(QLatin1String("Perturbation"), Qt::CaseInsensitive) == 0) {
            onShapeRows(index);
            return false;
        }
        const bool source = !index.data(ModelTreeModel::ChoicesRole).toStringList().isEmpty();
        if (index.column() == ModelTreeModel::ElementColumn && trigger != EditKeyPressed &&
            trigger != AllEditTriggers && !(source && trigger == DoubleClicked))
            return false;
        return QTreeView::edit(index, trigger, event);
    }
};

}  // namespace

ModelTreeDock::ModelTreeDock(ModelSession* session, QWidget* parent)
    : QDockWidget(tr("Model Tree"), parent), session_(session) {
    setObjectName(QStringLiteral("ModelTreeDock"));
    model_ = new ModelTreeModel(session, this);
    proxy_ = new QSortFilterProxyModel(this);
    proxy_->setSourceModel(model_);
    proxy_->setRecursiveFilteringEnabled(true);
    proxy_->setAutoAcceptChildRows(true);
    proxy_->setFilterCaseSensitivity(Qt::CaseInsensitive);
    proxy_->setFilterKeyColumn(-1);

    auto* box = new QWidget(this);
    auto* layout = new QVBoxLayout(box);
    layout->setContentsMargins(2, 2, 2, 2);
    search_ = new QLineEdit(box);
    search_->setObjectName(QStringLiteral("ModelTreeSearch"));
    search_->setPlaceholderText(tr("Search elements, names and values"));
    search_->setClearButtonEnabled(true);
    layout->addWidget(search_);
    auto* tree = new ElementTreeView(box);
    tree->onShapeRows = [this](const QModelIndex& i) {
        emit shapeRowsRequested(proxy_->mapToSource(i));
    };
    view_ = tree;
    view_->setObjectName(QStringLiteral("ModelTreeView"));
    view_->setModel(proxy_);
    view_->setItemDelegateForColumn(ModelTreeModel::ValueColumn, new ValueDelegate(view_));
    // A feedback synapse's source is chosen from the model's (other rows rename as text).
    view_->setItemDelegateForColumn(ModelTreeModel::ElementColumn, new ValueDelegate(view_));
    view_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                           QAbstractItemView::SelectedClicked);
    view_->setAlternatingRowColors(true);
    view_->setUniformRowHeights(true);
    view_->header()->setSectionResizeMode(QHeaderView::Interactive);  // the user may resize
    view_->header()->setStretchLastSection(true);
    view_->setColumnWidth(ModelTreeModel::ElementColumn, 185);
    view_->setColumnWidth(ModelTreeModel::ValueColumn, 130);
    connect(view_, &QTreeView::expanded, this, &ModelTreeDock::scheduleFit);
    connect(view_, &QTreeView::collapsed, this, &ModelTreeDock::scheduleFit);
    connect(model_, &QAbstractItemModel::modelReset, this, &ModelTreeDock::scheduleFit);
    connect(model_, &QAbstractItemModel::dataChanged, this, &ModelTreeDock::scheduleFit);
    layout->addWidget(view_);
    setWidget(box);

    connect(search_, &QLineEdit::textChanged, this, &ModelTreeDock::filterChanged);
    connect(view_->selectionModel(), &QItemSelectionModel::currentChanged, this,
            [this](const QModelIndex& current) {
                const QString name = model_->objectAt(proxy_->mapToSource(current));
                if (name != lastObject_) {
                    lastObject_ = name;
                    emit objectSelected(name);
                }
                emit currentElementChanged();
            });
    view_->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(view_, &QWidget::customContextMenuRequested, this, [this](const QPoint& at) {
        const QModelIndex i = view_->indexAt(at);
        if (i.isValid()) view_->setCurrentIndex(i);
        emit contextMenuRequested(proxy_->mapToSource(i), view_->viewport()->mapToGlobal(at));
    });
    connect(model_, &QAbstractItemModel::modelReset, this, &ModelTreeDock::currentElementChanged);
    connect(model_, &QAbstractItemModel::modelAboutToBeReset, this, &ModelTreeDock::saveExpansion);
    connect(model_, &QAbstractItemModel::modelReset, this, &ModelTreeDock::restoreExpansion);
    connect(session_, &ModelSession::modelReplaced, this, [this] {
        search_->clear();  // another file: the last one's search does not apply
        expanded_.clear();
        current_.clear();
        lastObject_.clear();
        view_->collapseAll();
        view_->expandToDepth(0);  // the file's sections, and the parameters in them
        view_->expand(proxy_->mapFromSource(model_->indexForPath(QStringLiteral("NeuromechanicFile/Parameters"))));
        emit objectSelected({});
    });
}

void ModelTreeDock::scheduleFit() {
    if (fitScheduled_) return;
    fitScheduled_ = true;
    QTimer::singleShot(0, this, &ModelTreeDock::fitColumns);
}

void ModelTreeDock::fitColumns() {
    fitScheduled_ = false;
    const QAbstractItemView* view = view_;  // (sizeHintForColumn is public there)
    const int element = view->sizeHintForColumn(ModelTreeModel::ElementColumn);
    if (element > view_->columnWidth(ModelTreeModel::ElementColumn))
        view_->setColumnWidth(ModelTreeModel::ElementColumn, element);
    const int value = std::min(view->sizeHintForColumn(ModelTreeModel::ValueColumn),
                               std::max(130, view_->viewport()->width() / 3));
    if (value > view_->columnWidth(ModelTreeModel::ValueColumn))
        view_->setColumnWidth(ModelTreeModel::ValueColumn, value);
}

void ModelTreeDock::filterChanged(const QString& text) {
    proxy_->setFilterFixedString(text);
    if (!text.isEmpty()) view_->expandAll();
}

void ModelTreeDock::saveExpansion() {
    expanded_.clear();
    std::function<void(const QModelIndex&)> walk = [&](const QModelIndex& parent) {
        for (int r = 0; r < proxy_->rowCount(parent); ++r) {
            const QModelIndex i = proxy_->index(r, 0, parent);
            if (view_->isExpanded(i)) {
                expanded_.push_back(rowChain(proxy_->mapToSource(i)));
                walk(i);
            }
        }
    };
    walk({});
    current_ = rowChain(proxy_->mapToSource(view_->currentIndex()));
}

void ModelTreeDock::restoreExpansion() {
    for (const auto& rows : expanded_)
        if (const QModelIndex i = fromRowChain(model_, rows); i.isValid())
            view_->expand(proxy_->mapFromSource(i));
    if (const QModelIndex i = fromRowChain(model_, current_); i.isValid())
        view_->setCurrentIndex(proxy_->mapFromSource(i));
}

void ModelTreeDock::select(const QModelIndex& sourceIndex) {
    QModelIndex i = proxy_->mapFromSource(sourceIndex);
    if (sourceIndex.isValid() && !i.isValid()) {  // hidden by the search: show everything
        search_->clear();
        i = proxy_->mapFromSource(sourceIndex);
    }
    if (!i.isValid()) {
        view_->selectionModel()->clearSelection();
        view_->selectionModel()->setCurrentIndex({}, QItemSelectionModel::Clear);
        return;
    }
    view_->scrollTo(i);
    view_->selectionModel()->setCurrentIndex(
        i, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

void ModelTreeDock::selectObject(const QString& name) {
    if (name.compare(lastObject_, Qt::CaseInsensitive) == 0 && !name.isEmpty()) return;
    select(model_->indexForObject(name));
}

const tinyxml2::XMLElement* ModelTreeDock::currentElement() const {
    return model_->element(proxy_->mapToSource(view_->currentIndex()));
}

bool ModelTreeDock::selectPath(const QString& path) {
    const QModelIndex i = model_->indexForPath(path);
    if (!i.isValid()) return false;
    select(i);
    return true;
}

}  // namespace sinew::gui
