#include "EquilibrationEditor.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QTabWidget>
#include <QToolButton>
#include <QSet>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <set>

#include "session/ModelSession.h"
#include "ModelTreeModel.h"
#include "ValueDelegate.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/model/DocumentEdits.h"
#include "sinew/model/FeedbackPath.h"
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
    // Two pages, so that the dock needs no more height than one table: the neurons'
    // equilibration settings, and the feedback synapses (Add and Remove beside the tabs).
    tabs_ = new QTabWidget(box);
    tabs_->setObjectName(QStringLiteral("EquilibrationTabs"));
    tabs_->setDocumentMode(true);
    tabs_->addTab(table_, tr("Neurons"));
    feedback_ = new QTableWidget(0, FeedbackColumnCount, tabs_);
    feedback_->setObjectName(QStringLiteral("FeedbackTable"));
    feedback_->setHorizontalHeaderLabels({tr("Neuron"), tr("Source"), tr("Gain"), tr("Delay (s)")});
    feedback_->horizontalHeaderItem(SourceColumn)
        ->setToolTip(tr("The quantity fed back: a DOF's position or velocity, a muscle's length, "
                        "velocity, fibre length, force or activation, a neuron's output"));
    feedback_->horizontalHeaderItem(GainColumn)
        ->setToolTip(tr("Neuron output per unit of the source (per rad, m, N, …)"));
    feedback_->horizontalHeaderItem(DelayColumn)
        ->setToolTip(
            tr("How long ago the source is read; before t = 0 it holds its initial value"));
    feedback_->verticalHeader()->setVisible(false);
    feedback_->verticalHeader()->setDefaultSectionSize(feedback_->fontMetrics().height() + 8);
    feedback_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    feedback_->setSelectionMode(QAbstractItemView::ExtendedSelection);
    // Neurons and sources are chosen from the model's (ChoicesRole of each item).
    feedback_->setItemDelegateForColumn(FeedbackNeuronColumn, new ValueDelegate(feedback_));
    feedback_->setItemDelegateForColumn(SourceColumn, new ValueDelegate(feedback_));
    tabs_->addTab(feedback_, tr("Feedback"));
    tabs_->setTabToolTip(1, tr("Feedback synapses: the neuron's input gains GAIN × (the source, "
                               "DELAY seconds ago)"));
    auto* corner = new QWidget(tabs_);
    auto* buttons = new QHBoxLayout(corner);
    buttons->setContentsMargins(0, 0, 0, 0);
    buttons->setSpacing(2);
    addFeedback_ = new QToolButton(corner);
    addFeedback_->setText(tr("Add Feedback"));
    addFeedback_->setObjectName(QStringLiteral("AddFeedback"));
    addFeedback_->setToolTip(
        tr("A feedback synapse onto the current row's neuron from the first unlocked joint's "
           "angle, gain 0, delay 0.05 s: then edit its cells"));
    removeFeedback_ = new QToolButton(corner);
    removeFeedback_->setText(tr("Remove"));
    removeFeedback_->setObjectName(QStringLiteral("RemoveFeedback"));
    removeFeedback_->setToolTip(tr("Remove the feedback synapses of the selected rows"));
    buttons->addWidget(addFeedback_);
    buttons->addWidget(removeFeedback_);
    tabs_->setCornerWidget(corner, Qt::TopRightCorner);
    // A header and a row at least: what the tab bar takes, the tables give back, so that
    // small windows keep the room they had for the 3-D view.
    for (QTableWidget* t : {table_, feedback_})
        t->setMinimumHeight(2 * t->verticalHeader()->defaultSectionSize());
    layout->addWidget(tabs_, 1);
    setWidget(box);
    connect(addFeedback_, &QToolButton::clicked, this, [this] { addFeedback(); });
    connect(removeFeedback_, &QToolButton::clicked, this, [this] { removeFeedback(); });
    connect(feedback_, &QTableWidget::itemChanged, this, &EquilibrationEditor::feedbackChanged);
    connect(tabs_, &QTabWidget::currentChanged, this, [this] {
        removeFeedback_->setEnabled(!feedbackRows_.empty() && tabs_->currentWidget() == feedback_);
    });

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
    addFeedback_->setEnabled(m != nullptr && !m->neurons.empty());
    removeFeedback_->setEnabled(m != nullptr);
    refresh();
}

void EquilibrationEditor::refresh() {
    const model::Model* m = session_->model();
    if (!m) {
        refreshFeedback();
        return;
    }
    if (table_->rowCount() != static_cast<int>(m->neurons.size())) {
        rebuild();
        return;
    }
    updating_ = true;
    const int type = static_cast<int>(m->parameters.equilibrationType);
    type_->setCurrentIndex(type);
    const bool userDefined = m->parameters.equilibrationType == model::EquilibrationType::UserDefined;
    // The output at the state shown, feedback included (the constant synapse alone when a
    // run has the Simulation).
    Eigen::VectorXd outputs;
    if (dynamics::Simulation* sim = session_->simulation()) outputs = sim->neuronOutputs();
    for (int r = 0; r < table_->rowCount(); ++r) {
        const model::Neuron& n = m->neurons[r];
        QString muscle;
        for (const auto& mu : m->muscles)
            if (mu.neuron == r) muscle = QString::fromStdString(mu.name);
        const double output =
            r < outputs.size() ? outputs[r] : std::clamp(n.synapse, n.outputLower, n.outputUpper);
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
    refreshFeedback();
}

void EquilibrationEditor::refreshFeedback() {
    const model::Model* m = session_->model();
    feedbackRows_.clear();
    if (m)
        for (int n = 0; n < static_cast<int>(m->neurons.size()); ++n)
            for (int k = 0; k < static_cast<int>(m->neurons[n].feedback.size()); ++k)
                feedbackRows_.push_back({n, k});
    QStringList neurons, sources;
    if (m) {
        for (const auto& n : m->neurons) neurons << QString::fromStdString(n.name);
        for (const auto& s : model::feedbackSources(*m)) sources << QString::fromStdString(s);
    }
    updating_ = true;
    const int rows = static_cast<int>(feedbackRows_.size());
    const QModelIndex current = feedback_->currentIndex();
    if (feedback_->rowCount() != rows) {
        feedback_->clearContents();
        feedback_->setRowCount(rows);
    }
    for (int r = 0; r < rows; ++r) {
        const model::Neuron& neuron = m->neurons[feedbackRows_[r].neuron];
        const model::FeedbackSynapse& f = neuron.feedback[feedbackRows_[r].index];
        const QString texts[FeedbackColumnCount] = {
            QString::fromStdString(neuron.name),
            QString::fromStdString(model::shortPath(*m, f.source)), number(f.gain),
            number(f.delay)};
        for (int c = 0; c < FeedbackColumnCount; ++c) {
            QTableWidgetItem* item = feedback_->item(r, c);
            if (!item) {
                item = new QTableWidgetItem;
                if (c == GainColumn || c == DelayColumn)
                    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
                feedback_->setItem(r, c, item);
            }
            item->setText(texts[c]);
            if (c == FeedbackNeuronColumn) item->setData(ModelTreeModel::ChoicesRole, neurons);
            if (c == SourceColumn) {
                item->setData(ModelTreeModel::ChoicesRole, sources);
                item->setToolTip(tr("%1 (%2), as written: %3")
                                     .arg(texts[c],
                                          QString::fromStdString(model::signalUnit(*m, f.source)),
                                          QString::fromStdString(f.path)));
            }
        }
    }
    if (current.isValid() && current.row() < rows)
        feedback_->setCurrentCell(current.row(), current.column(), QItemSelectionModel::NoUpdate);
    updating_ = false;
    // (Remove on the Neurons page would read as removing neurons.)
    removeFeedback_->setEnabled(rows > 0 && tabs_->currentWidget() == feedback_);
    tabs_->setTabText(1, rows > 0 ? tr("Feedback (%1)").arg(rows) : tr("Feedback"));
}

int EquilibrationEditor::findFeedback(const QString& neuron, int index) const {
    const model::Model* m = session_->model();
    if (!m) return -1;
    for (int r = 0; r < static_cast<int>(feedbackRows_.size()); ++r)
        if (feedbackRows_[r].index == index &&
            io::equalsIgnoreCase(m->neurons[feedbackRows_[r].neuron].name, neuron.toStdString()))
            return r;
    return -1;
}

void EquilibrationEditor::feedbackChanged(QTableWidgetItem* item) {
    if (updating_) return;
    setFeedback(item->row(), static_cast<FeedbackColumn>(item->column()), item->text());
}

bool EquilibrationEditor::setFeedback(int row, FeedbackColumn column, const QString& text) {
    const model::Model* m = session_->model();
    if (!m || row < 0 || row >= static_cast<int>(feedbackRows_.size())) return false;
    QList<int> rows;  // every selected row of this column when the edited one is selected
    bool rowSelected = false;
    for (const QTableWidgetItem* i : feedback_->selectedItems())
        if (i->column() == column && i->row() < static_cast<int>(feedbackRows_.size())) {
            rows << i->row();
            rowSelected = rowSelected || i->row() == row;
        }
    if (!rowSelected) rows = {row};
    const QString name = QString::fromStdString(m->neurons[feedbackRows_[row].neuron].name);
    const QString what = column == FeedbackNeuronColumn ? tr("neuron")
                         : column == SourceColumn       ? tr("source")
                         : column == GainColumn         ? tr("gain")
                                                        : tr("delay");
    const QString label = rows.size() == 1
                              ? tr("Set feedback %1 of %2").arg(what, name)
                              : tr("Set feedback %1 of %2 synapses").arg(what).arg(rows.size());
    const QString value = text.trimmed();
    double number = 0;
    if (column == GainColumn || column == DelayColumn) {
        bool ok = false;
        number = QLocale::c().toDouble(value, &ok);
        if (!ok || !std::isfinite(number)) {
            refreshFeedback();  // the Document's value comes back
            session_->refuseEdit(label, column == GainColumn
                                            ? tr("'%1' is not a number: the gain takes a finite "
                                                 "number (neuron output per unit of the source)")
                                                  .arg(value)
                                            : tr("'%1' is not a number: the delay takes a number "
                                                 "of seconds, 0 or more")
                                                  .arg(value));
            return false;
        }
    }
    // What each row becomes: the same neuron in place, another one a move.
    std::vector<model::FeedbackSynapseChange> changes;
    for (int r : rows) {
        const model::Neuron& n = m->neurons[feedbackRows_[r].neuron];
        const model::FeedbackSynapse& f = n.feedback[feedbackRows_[r].index];
        model::FeedbackSynapseChange c{
            {n.name, feedbackRows_[r].index}, n.name, {f.path, f.gain, f.delay}};
        switch (column) {
            case FeedbackNeuronColumn: c.to = value.toStdString(); break;
            case SourceColumn:
                // The same source in another spelling keeps the file's.
                if (!io::equalsIgnoreCase(model::shortPath(*m, f.source), value.toStdString()))
                    c.spec.path = value.toStdString();
                break;
            case GainColumn: c.spec.gain = number; break;
            case DelayColumn: c.spec.delay = number; break;
            default: break;
        }
        changes.push_back(std::move(c));
    }
    std::string why;
    const bool ok = session_->applyEdit(label, [&](io::Document& doc) {
        return model::changeFeedbackSynapses(doc, changes, &why);
    });
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    refresh();  // a refused edit shows the Document's values again
    return ok;
}

bool EquilibrationEditor::addFeedback(const QString& neuron) {
    const model::Model* m = session_->model();
    if (!m || m->neurons.empty()) return false;
    QString to = neuron;
    if (to.isEmpty()) {
        const int r = feedback_->currentRow();
        const int e = table_->currentRow();
        to = r >= 0 && r < static_cast<int>(feedbackRows_.size())
                 ? QString::fromStdString(m->neurons[feedbackRows_[r].neuron].name)
             : e >= 0 && e < static_cast<int>(m->neurons.size())
                 ? QString::fromStdString(m->neurons[e].name)
                 : QString::fromStdString(m->neurons.front().name);
    }
    // The first unlocked DOF's angle (a locked one would feed back a constant).
    const std::vector<std::string> sources = model::feedbackSources(*m);
    if (sources.empty()) return false;
    std::string path = sources.front();
    const auto order = m->dofOrder();
    for (int i = 0; i < static_cast<int>(order.size()); ++i)
        if (!m->dof(order[i]).locked) {
            path = model::shortPath(*m, {model::SignalKind::DofPosition, i});
            break;
        }
    const model::FeedbackSynapseSpec spec{path, 0.0, 0.05};
    std::string why;
    const QString label = tr("Add Synapse %1 to %2").arg(QString::fromStdString(spec.path), to);
    const bool ok = session_->applyEdit(label, [&](io::Document& doc) {
        return model::addFeedbackSynapse(doc, to.toStdString(), spec, &why) != nullptr;
    });
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    refresh();
    if (ok) {  // the new row, ready for its source and gain
        int k = 0;
        while (findFeedback(to, k + 1) >= 0) ++k;
        if (const int row = findFeedback(to, k); row >= 0) {
            tabs_->setCurrentWidget(feedback_);
            feedback_->setCurrentCell(row, SourceColumn);
        }
    }
    return ok;
}

bool EquilibrationEditor::removeFeedback(QList<int> rows) {
    const model::Model* m = session_->model();
    if (!m) return false;
    if (rows.isEmpty())
        for (const QTableWidgetItem* i : feedback_->selectedItems()) rows << i->row();
    if (rows.isEmpty() && feedback_->currentRow() >= 0) rows << feedback_->currentRow();
    std::set<std::pair<std::string, int>> unique;  // a row selected in several columns
    std::vector<model::FeedbackSynapseRef> doomed;
    for (int r : rows)
        if (r >= 0 && r < static_cast<int>(feedbackRows_.size())) {
            const std::string& neuron = m->neurons[feedbackRows_[r].neuron].name;
            if (unique.emplace(neuron, feedbackRows_[r].index).second)
                doomed.push_back({neuron, feedbackRows_[r].index});
        }
    if (doomed.empty()) return false;
    const QString label =
        doomed.size() == 1
            ? tr("Remove feedback synapse of %1").arg(QString::fromStdString(doomed[0].neuron))
            : tr("Remove %1 feedback synapses").arg(doomed.size());
    std::string why;
    const bool ok = session_->applyEdit(
        label, [&](io::Document& doc) { return model::removeFeedbackSynapses(doc, doomed, &why); });
    if (!ok && !why.empty()) session_->refuseEdit(label, QString::fromStdString(why));
    refresh();
    return ok;
}

void EquilibrationEditor::typeChosen(int index) {
    if (index < 0 || index >= 3) return;
    const std::string type = model::toString(static_cast<model::EquilibrationType>(index));
    session_->applyEdit(tr("Set EquilibrationType"), [type](io::Document& doc) {
        return model::setEquilibrationType(doc, type);
    });
    refresh();
}

void EquilibrationEditor::itemChanged(QTableWidgetItem* item) {
    if (updating_) return;
    bool ok = false;
    const QString text = item->text().trimmed();
    const double v = text.toDouble(&ok);
    if (!ok || !std::isfinite(v)) {
        // Said, as the tree says it, and the Document's value comes back.
        const Column column = static_cast<Column>(item->column());
        const QString neuron = table_->item(item->row(), NeuronColumn)->text();
        refresh();
        session_->refuseEdit(
            tr("Set %1 of %2").arg(QString::fromLatin1(columnTag(column)), neuron),
            tr("'%1' is not a number: %2 takes a finite number (neuron output units)")
                .arg(text, table_->horizontalHeaderItem(column)->text()));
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
    std::vector<model::NeuronEqTarget> neurons;
    for (int r : rows)
        neurons.push_back({m->neurons[r].name, m->neurons[r].eqLower, m->neurons[r].eqUpper});
    const model::NeuronEqSetting setting =
        column == CCostColumn   ? model::NeuronEqSetting::CCost
        : column == LowerColumn ? model::NeuronEqSetting::LowerBound
        : column == UpperColumn ? model::NeuronEqSetting::UpperBound
                                : model::NeuronEqSetting::QCost;
    const QString tag = QString::fromLatin1(columnTag(column));
    const QString label =
        neurons.size() == 1 ? tr("Set %1 of %2").arg(tag, QString::fromStdString(neurons[0].neuron))
                            : tr("Set %1 of %2 neurons").arg(tag).arg(neurons.size());
    QString error;
    const bool ok = session_->applyEdit(
        label,
        [&](io::Document& doc) {
            return model::setNeuronsEquilibration(doc, neurons, setting, value);
        },
        &error);
    refresh();
    return ok;
}

}  // namespace sinew::gui
