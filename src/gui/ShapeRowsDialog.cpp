#include "ShapeRowsDialog.h"

#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

namespace sinew::gui {

ShapeRowsDialog::ShapeRowsDialog(const QString& title, const QString& shapeType,
                                 const std::vector<model::ShapeRow>& rows, QWidget* parent)
    : QDialog(parent), rows_(rows) {
    setWindowTitle(title);
    auto* layout = new QVBoxLayout(this);
    auto* intro = new QLabel(
        tr("%1: each row is three numbers; the rows add up (so do the perturbation's shapes).")
            .arg(shapeType),
        this);
    intro->setWordWrap(true);
    layout->addWidget(intro);
    const auto words = model::shapeRowMeaning(shapeType.toStdString());
    table_ = new QTableWidget(0, 3, this);
    table_->setObjectName(QStringLiteral("ShapeRows"));
    table_->setHorizontalHeaderLabels({QString::fromStdString(words[0]),
                                       QString::fromStdString(words[1]),
                                       QString::fromStdString(words[2])});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    // Wide enough for every header ("standard deviation (s)") in full.
    int width = 0;
    for (const auto& w : words)
        width += table_->fontMetrics().horizontalAdvance(QString::fromStdString(w)) + 24;
    table_->setMinimumWidth(width + 60);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    for (const auto& r : rows) addRow(r);
    layout->addWidget(table_);
    auto* buttons = new QHBoxLayout;
    add_ = new QPushButton(tr("Add Row"), this);
    add_->setObjectName(QStringLiteral("AddShapeRow"));
    add_->setToolTip(tr("One more row, a copy of the last (or of the selected) to edit"));
    remove_ = new QPushButton(tr("Remove Row"), this);
    remove_->setObjectName(QStringLiteral("RemoveShapeRow"));
    remove_->setToolTip(tr("Remove the selected row (the last when none is)"));
    buttons->addWidget(add_);
    buttons->addWidget(remove_);
    buttons->addStretch(1);
    layout->addLayout(buttons);
    connect(add_, &QPushButton::clicked, this, [this] {
        const int from = table_->currentRow() >= 0 ? table_->currentRow() : table_->rowCount() - 1;
        model::ShapeRow r{0, 1, 0};
        for (int c = 0; c < 3 && from >= 0; ++c)
            if (const auto* item = table_->item(from, c))
                r[c] = QLocale::c().toDouble(item->text().trimmed());
        addRow(r);
        table_->setCurrentCell(table_->rowCount() - 1, 0);
    });
    connect(remove_, &QPushButton::clicked, this, [this] {
        const int row = table_->currentRow() >= 0 ? table_->currentRow() : table_->rowCount() - 1;
        if (row >= 0) table_->removeRow(row);
    });
    problem_ = new QLabel(this);
    problem_->setObjectName(QStringLiteral("Problem"));
    problem_->setWordWrap(true);
    problem_->setStyleSheet(QStringLiteral("color: #b00020"));
    problem_->hide();
    layout->addWidget(problem_);
    auto* box = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(box, &QDialogButtonBox::accepted, this, &ShapeRowsDialog::accept);
    connect(box, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(box);
}

void ShapeRowsDialog::addRow(const model::ShapeRow& row) {
    const int r = table_->rowCount();
    table_->insertRow(r);
    for (int c = 0; c < 3; ++c)
        table_->setItem(r, c,
                        new QTableWidgetItem(QString::fromStdString(model::formatNumber(row[c]))));
}

QString ShapeRowsDialog::problem() const {
    return problem_->isVisible() ? problem_->text() : QString();
}

void ShapeRowsDialog::accept() {
    std::vector<model::ShapeRow> rows;
    for (int r = 0; r < table_->rowCount(); ++r) {
        model::ShapeRow row{};
        for (int c = 0; c < 3; ++c) {
            const QString text =
                table_->item(r, c) ? table_->item(r, c)->text().trimmed() : QString();
            bool ok = false;
            const double v = QLocale::c().toDouble(text, &ok);
            if (!ok || !std::isfinite(v)) {
                problem_->setText(tr("Row %1, %2: '%3' is not a number.")
                                      .arg(r + 1)
                                      .arg(table_->horizontalHeaderItem(c)->text(), text));
                problem_->show();
                table_->setCurrentCell(r, c);
                return;
            }
            row[c] = v;
        }
        rows.push_back(row);
    }
    rows_ = std::move(rows);
    problem_->hide();
    QDialog::accept();
}

}  // namespace sinew::gui
