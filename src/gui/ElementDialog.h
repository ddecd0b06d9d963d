#pragma once
// A small form for a new element of the body file (Add -> Body, Degree of Freedom, Muscle,
// Neuron): text, choices, numbers and check boxes, each under a key. Numbers are checked
// on OK (how many, finite) and a field that is wrong says so and keeps the dialog open.
#include <QDialog>
#include <QMap>
#include <QString>
#include <functional>
#include <vector>

class QCheckBox;
class QComboBox;
class QFormLayout;
class QLabel;
class QLineEdit;

namespace sinew::gui {

class ElementDialog : public QDialog {
    Q_OBJECT
public:
    ElementDialog(const QString& title, const QString& intro, QWidget* parent = nullptr);

    QLineEdit* addText(const QString& key, const QString& label, const QString& value,
                       const QString& tip = {});
    QComboBox* addChoice(const QString& key, const QString& label, const QStringList& choices,
                         const QString& current, const QString& tip = {});
    // `count` numbers separated by spaces ("0 0.24 0").
    QLineEdit* addNumbers(const QString& key, const QString& label,
                          const std::vector<double>& values, const QString& tip = {});
    QCheckBox* addCheck(const QString& key, const QString& label, bool checked,
                        const QString& tip = {});
    // A rule for a text field, checked on OK: the message for text it refuses, "" when fine.
    void setRule(const QString& key, std::function<QString(const QString&)> rule);

    QString text(const QString& key) const;  // a text field's trimmed text, or a choice
    std::vector<double> numbers(const QString& key) const;
    bool checked(const QString& key) const;
    QWidget* field(const QString& key) const { return fields_.value(key); }
    // The message shown when OK was refused, "" otherwise.
    QString problem() const;

    void accept() override;

private:
    QFormLayout* form_;
    QLabel* problem_;
    QMap<QString, QWidget*> fields_;
    QMap<QString, int> counts_;  // numbers fields: how many
    QMap<QString, std::function<QString(const QString&)>> rules_;
};

// Numbers separated by spaces or commas; false unless there are `count`, all finite.
bool parseNumbers(const QString& text, int count, std::vector<double>& out);

}  // namespace sinew::gui
