#pragma once
// Long work off the GUI thread with a modal progress dialog: the work runs on a worker
// thread and reports done of total; Cancel asks it to stop (it polls the flag) and the
// dialog waits for it to finish what it began. The window stays painted meanwhile.
#include <QString>
#include <atomic>
#include <cstddef>
#include <functional>

class QWidget;

namespace sinew::gui {

struct WorkProgress {
    std::atomic<std::size_t> done{0}, total{0};
    std::atomic<bool> stop{false};  // set by Cancel
};

// Runs work(progress) on a worker thread and returns when it has returned; true unless the
// user cancelled.
bool runWithProgress(QWidget* parent, const QString& title, const QString& label,
                     const std::function<void(WorkProgress&)>& work);

}  // namespace sinew::gui
