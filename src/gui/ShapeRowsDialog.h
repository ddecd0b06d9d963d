#pragma once
// The rows of a perturbation's shape (<ShapeParameters>) as a small table: three numbers a
// row, headed by what they mean under the shape's type (start, duration, amplitude for a
// SquarePulse; frequency, phase, amplitude for a SineWave; ...), with rows added and removed.
// OK checks that every cell is a finite number (the ranges are the compiler's to say, when
// the rows are applied) and says which is not, keeping the dialog open.
#include <QDialog>
#include <vector>

#include "sinew/model/DocumentEdits.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace sinew::gui {

class ShapeRowsDialog : public QDialog {
    Q_OBJECT
public:
    ShapeRowsDialog(const QString& title, const QString& shapeType,
                    const std::vector<model::ShapeRow>& rows, QWidget* parent = nullptr);

    QTableWidget* table() const { return table_; }
    QPushButton* addRowButton() const { return add_; }
    QPushButton* removeRowButton() const { return remove_; }
    // The rows as typed (valid after OK).
    std::vector<model::ShapeRow> rows() const { return rows_; }
    QString problem() const;

    void accept() override;

private:
    void addRow(const model::ShapeRow& row);

    QTableWidget* table_;
    QPushButton* add_;
    QPushButton* remove_;
    QLabel* problem_;
    std::vector<model::ShapeRow> rows_;
};

}  // namespace sinew::gui
