#include "EquilibrationEditor.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QSet>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "ModelSession.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/model/DocumentEdits.h"
#include "sinew/model/Vocabulary.h"

namespace sinew::gui {

namespace {

QString number(double v) { return QString::fromStdString(model::formatNumber(v)); }

const char* columnTag(EquilibrationEditor::Column c) {
    switch (c) {
        case EquilibrationEditor::CCostColumn: return "EqCCost";
        case EquilibrationEditor::LowerColumn:
        case EquilibrationEditor::UpperColumn: return "EqBounds";
        case EquilibrationEditor::QCostColumn: return "EqQCost";
        default: return "";
    }
}

}  // namespace

EquilibrationEditor::EquilibrationEditor(ModelSession* session, QWidget* parent)
    : QDockWidget(tr("Equilibration"), parent), session_(session) {
    setObjectName(QStringLiteral("EquilibrationEditor"));
    auto* box = new QWidget(this);
    auto* layout = new QVBoxLayout(box);
    layout->setContentsMargins(4, 4, 4, 4);
    auto* top = new QHBoxLayout;
    top->addWidget(new QLabel(tr("EquilibrationType:"), box));
    type_ = new QComboBox(box);
    type_->setObjectName(QStringLiteral("EquilibrationType"));
    for (const auto t : model::element("Parameters", "EquilibrationType").choices)
        type_->addItem(QString::fromUtf8(t.data(), static_cast<int>(t.size())));
    type_->setToolTip(tr("MinimumActivation: Q = diag(1/UB²); MinimumForce: Q = I; "
                         "UserDefined: Q from each neuron's EqQCost"));
    type_->setMinimumContentsLength(6);  // narrow docks stay possible
    type_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    top->addWidget(type_, 1);
    equilibrate_ = new QPushButton(tr("Equilibrate"), box);
    equilibrate_->setObjectName(QStringLiteral("EquilibrateButton"));
    equilibrate_->setToolTip(tr("Tools → Equilibrate (F6)"));
    top->addWidget(equilibrate_);
    layout->addLayout(top);

    table_ = new QTableWidget(0, ColumnCount, box);
    table_->setObjectName(QStringLiteral("EquilibrationTable"));
    table_->setHorizontalHeaderLabels({tr("Neuron"), tr("Muscle"), tr("EqCCost"), tr("Low"),
                                       tr("High"), tr("EqQCost"), tr("Output")});
    table_->horizontalHeaderItem(LowerColumn)->setToolTip(tr("EqBounds: lower bound (neuron output units)"));
    table_->horizontalHeaderItem(UpperColumn)->setToolTip(tr("EqBounds: upper bound (neuron output units)"));
    table_->horizontalHeaderItem(CCostColumn)->setToolTip(tr("Linear cost c (neuron output units)"));
    table_->horizontalHeaderItem(QCostColumn)->setToolTip(tr("Quadratic cost (UserDefined only)"));
    table_->horizontalHeaderItem(ActivationColumn)
        ->setToolTip(tr("The neuron's output (the muscle's activation), set by equilibration"));
    table_->verticalHeader()->setVisible(false);
    table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 8);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
    layout->addWidget(table_, 1);
    setWidget(box);

    connect(equilibrate_, &QPushButton::clicked, this, &EquilibrationEditor::equilibrateRequested);
    connect(type_, &QComboBox::activated, this, &EquilibrationEditor::typeChosen);
    connect(table_, &QTableWidget::itemChanged, this, &EquilibrationEditor::itemChanged);
    connect(session_, &ModelSession::modelReplaced, this, &EquilibrationEditor::rebuild);
    connect(session_, &ModelSession::documentChanged, this, &EquilibrationEditor::refresh);
    connect(session_, &ModelSession::simulationRebuilt, this, &EquilibrationEditor::refresh);
    rebuild();
}

int EquilibrationEditor::findNeuron(const QString& name) const {
    for (int r = 0; r < table_->rowCount(); ++r)
        if (table_->item(r, NeuronColumn)->text().compare(name, Qt::CaseInsensitive) == 0) return r;
    return -1;
}

void EquilibrationEditor::rebuild() {
    updating_ = true;
    const model::Model* m = session_->model();
    table_->setRowCount(m ? static_cast<int>(m->neurons.size()) : 0);
    for (int r = 0; r < table_->rowCount(); ++r)
        for (int c = 0; c < ColumnCount; ++c) {
            auto* item = new QTableWidgetItem;
            if (c == NeuronColumn || c == MuscleColumn || c == ActivationColumn)
                item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
            else
                item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            table_->setItem(r, c, item);
        }
    updating_ = false;
    type_->setEnabled(m != nullptr);
    equilibrate_->setEnabled(m != nullptr);
    refresh();
}

void EquilibrationEditor::refresh() {
    const model::Model* m = session_->model();
    if (!m) return;
    if (table_->rowCount() != static_cast<int>(m->neurons.size())) {
        rebuild();
        return;
    }
    updating_ = true;
    const int type = static_cast<int>(m->parameters.equilibrationType);
    type_->setCurrentIndex(type);
    const bool userDefined = m->parameters.equilibrationType == model::EquilibrationType::UserDefined;
    for (int r = 0; r < table_->rowCount(); ++r) {
        const model::Neuron& n = m->neurons[r];
        QString muscle;
        for (const auto& mu : m->muscles)
            if (mu.neuron == r) muscle = QString::fromStdString(mu.name);
        const double output = std::clamp(n.synapse, n.outputLower, n.outputUpper);
        table_->item(r, NeuronColumn)->setText(QString::fromStdString(n.name));
        table_->item(r, MuscleColumn)->setText(muscle);
        table_->item(r, CCostColumn)->setText(number(n.eqCCost));
        table_->item(r, LowerColumn)->setText(number(n.eqLower));
        table_->item(r, UpperColumn)->setText(number(n.eqUpper));
        QTableWidgetItem* q = table_->item(r, QCostColumn);
        q->setText(n.eqQCost ? number(*n.eqQCost) : QString());
        q->setFlags(userDefined ? (Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsEditable)
                                : Qt::ItemIsSelectable);
        q->setToolTip(userDefined ? QString() : tr("Used by UserDefined equilibration only"));
        table_->item(r, ActivationColumn)->setText(QLocale::c().toString(output, 'f', 3));
    }
    updating_ = false;
}

void EquilibrationEditor::typeChosen(int index) {
    if (index < 0 || index >= 3) return;
    const std::string type = model::toString(static_cast<model::EquilibrationType>(index));
    session_->applyEdit(tr("Set EquilibrationType"), [type](io::Document& doc) {
        model::setEquilibrationType(doc, type);
        return true;
    });
    refresh();
}

void EquilibrationEditor::itemChanged(QTableWidgetItem* item) {
    if (updating_) return;
    bool ok = false;
    const double v = item->text().trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(v)) {
        refresh();  // not a number: back to the Document's value
        return;
    }
    setValue(item->row(), static_cast<Column>(item->column()), v);
}

bool EquilibrationEditor::setValue(int row, Column column, double value) {
    const model::Model* m = session_->model();
    if (!m || row < 0 || row >= table_->rowCount() || column < CCostColumn || column > QCostColumn)
        return false;
    // The rows to set: every selected row of this column when the edited one is selected.
    QList<int> rows;
    bool rowSelected = false;
    for (const QTableWidgetItem* i : table_->selectedItems())
        if (i->column() == column) {
            rows << i->row();
            rowSelected = rowSelected || i->row() == row;
        }
    if (!rowSelected) rows = {row};
    std::vector<std::string> names;
    std::vector<std::pair<double, double>> bounds;
    for (int r : rows) {
        names.push_back(m->neurons[r].name);
        bounds.emplace_back(m->neurons[r].eqLower, m->neurons[r].eqUpper);
    }
    const QString tag = QString::fromLatin1(columnTag(column));
    const QString label = names.size() == 1
                              ? tr("Set %1 of %2").arg(tag, QString::fromStdString(names[0]))
                              : tr("Set %1 of %2 neurons").arg(tag).arg(names.size());
    QString error;
    const bool ok = session_->applyEdit(
        label,
        [&](io::Document& doc) {
            bool all = true;
            for (std::size_t k = 0; k < names.size(); ++k) {
                switch (column) {
                    case CCostColumn: all = model::setNeuronEqCCost(doc, names[k], value) && all; break;
                    case LowerColumn:
                        all = model::setNeuronEqBounds(doc, names[k], value, bounds[k].second) && all;
                        break;
                    case UpperColumn:
                        all = model::setNeuronEqBounds(doc, names[k], bounds[k].first, value) && all;
                        break;
                    case QCostColumn: all = model::setNeuronEqQCost(doc, names[k], value) && all; break;
                    default: break;
                }
            }
            return all;
        },
        &error);
    refresh();
    return ok;
}

}  // namespace sinew::gui
