#include "WindowShortcuts.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QKeyEvent>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QSpinBox>
#include <QTextDocument>
#include <QTextEdit>
#include <QWidget>

namespace sinew::gui {

namespace {

// A spin box's text differs from the value it holds: typed, not yet committed with Enter.
bool uncommitted(const QAbstractSpinBox* spin) {
    if (const auto* d = qobject_cast<const QDoubleSpinBox*>(spin))
        return d->cleanText() != d->textFromValue(d->value());
    if (const auto* i = qobject_cast<const QSpinBox*>(spin)) {
        bool ok = false;
        const int typed = i->locale().toInt(i->cleanText(), &ok);
        return !ok || typed != i->value();
    }
    return true;  // another kind: it keeps its keys
}

bool within(const QWidget* w, const QWidget* window) {
    for (; w; w = w->parentWidget())  // parents, across floating docks' own windows
        if (w == window) return true;
    return false;
}

}  // namespace

WindowShortcuts::WindowShortcuts(QWidget* window) : QObject(window), window_(window) {
    qApp->installEventFilter(this);
}

WindowShortcuts::~WindowShortcuts() {
    if (qApp) qApp->removeEventFilter(this);
}

bool WindowShortcuts::fieldNeedsKey(const QWidget* focus, const QKeyEvent* key) {
    const auto* spin = qobject_cast<const QAbstractSpinBox*>(focus);
    const auto* line = qobject_cast<const QLineEdit*>(focus);
    if (!line && spin) line = spin->findChild<QLineEdit*>();
    if (const auto* combo = qobject_cast<const QComboBox*>(focus); !line && combo)
        line = combo->lineEdit();
    const auto* text = qobject_cast<const QTextEdit*>(focus);
    const auto* plain = qobject_cast<const QPlainTextEdit*>(focus);
    if (!line && !text && !plain) return false;  // not a text field
    const bool readOnly = line   ? line->isReadOnly()
                          : text ? text->isReadOnly()
                                 : plain->isReadOnly();

    const Qt::KeyboardModifiers mods = key->modifiers() & ~(Qt::ShiftModifier | Qt::KeypadModifier);
    if (mods == Qt::NoModifier && !key->text().isEmpty() && key->text().front().isPrint())
        return !readOnly;  // typing (a one-letter shortcut such as F never takes a letter)
    const bool undo = key->matches(QKeySequence::Undo), redo = key->matches(QKeySequence::Redo);
    if (undo || redo) {
        if (readOnly) return false;
        if (spin && !uncommitted(spin)) return false;  // the value is the window's to undo
        if (line) return undo ? line->isUndoAvailable() : line->isRedoAvailable();
        const QTextDocument* doc = text ? text->document() : plain->document();
        return undo ? doc->isUndoAvailable() : doc->isRedoAvailable();
    }
    if (key->matches(QKeySequence::Copy)) return true;
    for (const auto k :
         {QKeySequence::Cut, QKeySequence::Paste, QKeySequence::SelectAll, QKeySequence::Delete,
          QKeySequence::Backspace, QKeySequence::DeleteStartOfWord, QKeySequence::DeleteEndOfWord,
          QKeySequence::DeleteEndOfLine, QKeySequence::DeleteCompleteLine})
        if (key->matches(k)) return !readOnly || k == QKeySequence::SelectAll;
    return false;  // navigation bindings such as Ctrl+E (end of line) give way
}

bool WindowShortcuts::eventFilter(QObject* watched, QEvent* event) {
    if (event->type() != QEvent::ShortcutOverride || !window_) return false;
    const auto* focus = qobject_cast<QWidget*>(watched);
    if (!focus || !within(focus, window_)) return false;
    const auto* key = static_cast<QKeyEvent*>(event);
    const QKeySequence pressed(
        QKeyCombination(key->modifiers() & ~Qt::KeypadModifier, Qt::Key(key->key())));
    bool windowAction = false;
    for (const QAction* a : window_->findChildren<QAction*>())
        if (a->isEnabled() && a->shortcutContext() != Qt::WidgetShortcut &&
            a->shortcutContext() != Qt::WidgetWithChildrenShortcut &&
            a->shortcuts().contains(pressed)) {
            windowAction = true;
            break;
        }
    if (!windowAction || fieldNeedsKey(focus, key)) return false;
    event->ignore();  // not claimed: the shortcut map triggers the action
    return true;
}

}  // namespace sinew::gui
