#pragma once
// Makes the window's shortcuts work wherever the focus is. A focused text field claims,
// through Qt's ShortcutOverride, every key it has a use for: a spin box takes Ctrl+Z for its
// own text even after Enter committed the value, a line edit takes Ctrl+E (end of line on
// X11). This filter gives such a key to the window's action instead, and leaves it to the
// field only when the field really needs it: text keys (Copy, Paste, Delete, ...) in an
// editable field, and Undo/Redo while the field holds an edit of its own that is not
// committed yet (text typed in a spin box before Enter, in a line edit, in a tree cell
// being edited).
#include <QObject>
#include <QPointer>

class QKeyEvent;
class QWidget;

namespace sinew::gui {

class WindowShortcuts : public QObject {
    Q_OBJECT
public:
    // Watches the application's events for the shortcuts of `window`'s actions (its direct
    // QAction children), in the window and in its floating docks.
    explicit WindowShortcuts(QWidget* window);
    ~WindowShortcuts() override;

    // True when `focus` needs this key for an edit of its own (see above).
    static bool fieldNeedsKey(const QWidget* focus, const QKeyEvent* key);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    QPointer<QWidget> window_;
};

}  // namespace sinew::gui
