#include "ProgressRun.h"

#include <QEventLoop>
#include <QProgressDialog>
#include <QTimer>
#include <thread>

namespace sinew::gui {

bool runWithProgress(QWidget* parent, const QString& title, const QString& label,
                     const std::function<void(WorkProgress&)>& work) {
    WorkProgress progress;
    std::atomic<bool> finished{false};
    QProgressDialog dialog(label, QProgressDialog::tr("Cancel"), 0, 0, parent);
    dialog.setWindowTitle(title);
    dialog.setWindowModality(Qt::WindowModal);
    dialog.setMinimumDuration(0);  // at once: until it shows, the window would take clicks
    dialog.setAutoReset(false);
    dialog.setAutoClose(false);
    QObject::connect(&dialog, &QProgressDialog::canceled, &dialog, [&] {
        progress.stop = true;
        dialog.setLabelText(QProgressDialog::tr("Stopping after the work already begun…"));
    });
    QEventLoop loop;
    QTimer poll;  // the worker never touches a widget: the GUI thread polls its counters
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (finished) {
            loop.quit();
            return;
        }
        const std::size_t total = progress.total;
        if (total > 0) {
            dialog.setMaximum(static_cast<int>(std::min<std::size_t>(total, 1 << 30)));
            dialog.setValue(static_cast<int>(std::min<std::size_t>(progress.done, total)));
        }
    });
    std::thread worker([&] {
        work(progress);
        finished = true;
    });
    dialog.show();
    poll.start(50);
    loop.exec();  // the dialog is modal: only its Cancel reaches the user
    worker.join();
    return !progress.stop;
}

}  // namespace sinew::gui
