#include "ElementDialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QRegularExpression>
#include <QVBoxLayout>
#include <cmath>

#include "sinew/model/DocumentEdits.h"

namespace sinew::gui {

bool parseNumbers(const QString& text, int count, std::vector<double>& out) {
    out.clear();
    static const QRegularExpression separators(QStringLiteral("[\\s,]+"));
    for (const QString& word : text.split(separators, Qt::SkipEmptyParts)) {
        bool ok = false;
        const double v = QLocale::c().toDouble(word, &ok);
        if (!ok || !std::isfinite(v)) return false;
        out.push_back(v);
    }
    return static_cast<int>(out.size()) == count;
}

ElementDialog::ElementDialog(const QString& title, const QString& intro, QWidget* parent)
    : QDialog(parent) {
    setWindowTitle(title);
    auto* layout = new QVBoxLayout(this);
    if (!intro.isEmpty()) {
        auto* label = new QLabel(intro, this);
        label->setWordWrap(true);
        layout->addWidget(label);
    }
    form_ = new QFormLayout;
    layout->addLayout(form_);
    problem_ = new QLabel(this);
    problem_->setObjectName(QStringLiteral("Problem"));
    problem_->setWordWrap(true);
    problem_->setStyleSheet(QStringLiteral("color: #b00020"));
    problem_->hide();
    layout->addWidget(problem_);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &ElementDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(buttons);
}

QLineEdit* ElementDialog::addText(const QString& key, const QString& label, const QString& value,
                                  const QString& tip) {
    auto* e = new QLineEdit(value, this);
    e->setObjectName(key);
    e->setToolTip(tip);
    form_->addRow(label, e);
    fields_[key] = e;
    return e;
}

QComboBox* ElementDialog::addChoice(const QString& key, const QString& label,
                                    const QStringList& choices, const QString& current,
                                    const QString& tip) {
    auto* c = new QComboBox(this);
    c->setObjectName(key);
    c->addItems(choices);
    c->setCurrentText(current);
    c->setToolTip(tip);
    form_->addRow(label, c);
    fields_[key] = c;
    return c;
}

QLineEdit* ElementDialog::addNumbers(const QString& key, const QString& label,
                                     const std::vector<double>& values, const QString& tip) {
    QStringList words;
    for (double v : values) words << QString::fromStdString(model::formatNumber(v));
    QLineEdit* e = addText(key, label, words.join(' '), tip);
    counts_[key] = static_cast<int>(values.size());
    return e;
}

QCheckBox* ElementDialog::addCheck(const QString& key, const QString& label, bool checked,
                                   const QString& tip) {
    auto* c = new QCheckBox(label, this);
    c->setObjectName(key);
    c->setChecked(checked);
    c->setToolTip(tip);
    form_->addRow(QString(), c);
    fields_[key] = c;
    return c;
}

void ElementDialog::setRule(const QString& key, std::function<QString(const QString&)> rule) {
    rules_[key] = std::move(rule);
}

QString ElementDialog::text(const QString& key) const {
    if (const auto* e = qobject_cast<const QLineEdit*>(fields_.value(key)))
        return e->text().trimmed();
    if (const auto* c = qobject_cast<const QComboBox*>(fields_.value(key))) return c->currentText();
    return {};
}

std::vector<double> ElementDialog::numbers(const QString& key) const {
    std::vector<double> v;
    parseNumbers(text(key), counts_.value(key), v);
    return v;
}

bool ElementDialog::checked(const QString& key) const {
    const auto* c = qobject_cast<const QCheckBox*>(fields_.value(key));
    return c && c->isChecked();
}

QString ElementDialog::problem() const {
    return problem_->isVisible() ? problem_->text() : QString();
}

void ElementDialog::accept() {
    for (auto it = counts_.cbegin(); it != counts_.cend(); ++it) {
        std::vector<double> v;
        QWidget* w = fields_.value(it.key());
        if (!w->isEnabled() || parseNumbers(text(it.key()), it.value(), v)) continue;
        QString label = it.key();
        if (auto* l = qobject_cast<QLabel*>(form_->labelForField(w))) label = l->text().remove(':');
        problem_->setText(it.value() == 1
                              ? tr("%1 takes one number, e.g. 0.11.").arg(label)
                              : tr("%1 takes %2 numbers separated by spaces, e.g. %3.")
                                    .arg(label)
                                    .arg(it.value())
                                    .arg(it.value() == 3 ? QStringLiteral("0 0.24 0")
                                                         : QStringLiteral("0 0 0 0 0 0")));
        problem_->show();
        w->setFocus();
        return;
    }
    for (auto it = rules_.cbegin(); it != rules_.cend(); ++it) {
        const QString why = it.value()(text(it.key()));
        if (why.isEmpty()) continue;
        problem_->setText(why);
        problem_->show();
        fields_.value(it.key())->setFocus();
        return;
    }
    problem_->hide();
    QDialog::accept();
}

}  // namespace sinew::gui
