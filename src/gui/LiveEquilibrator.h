#pragma once
// Live equilibration (Degrees of Freedom -> Equilibrate while dragging): every posture edit
// of the joint editor is equilibrated (F6) and its stability analysed on a worker thread,
// and the equilibrium is written into the Document merged into the edit's own undo step, so
// one drag stays one undo step that undoes the posture and the activations together.
//
// Why a worker: F6 and the stability analysis take a few milliseconds, a slider sends tens
// of changes a second, and the GUI thread must keep drawing. The worker has one slot for the
// newest request: a request that arrives while another waits replaces it, so a burst of
// changes costs one equilibrium per posture the worker gets to, and the last posture always
// wins. Each request carries its own copy of the compiled Model, from which the worker builds
// its own Simulation (dynamics::makeSimulation, 0.3 ms for the tutorial's model): Simulations
// are never shared between threads. Results come back to the GUI thread by a queued call,
// tagged with their request's version; one for an older posture, another model, or a
// Document that changed since (another edit, an undo, a run) is dropped.
#include <QObject>
#include <QString>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/Stability.h"
#include "sinew/model/Model.h"

class QUndoCommand;

namespace sinew::gui {

class ModelSession;

// What the worker computed for one request.
struct LiveResult {
    quint64 version = 0;
    std::vector<double> positions;  // the posture equilibrated (DOF state order)
    analysis::EquilibrationResult equilibrium;
    std::optional<analysis::StabilityReport> stability;  // when solved
    QString error;       // non-empty: the model could not be simulated
    double seconds = 0;  // worker time: Simulation, F6 and stability
};

class LiveEquilibrator : public QObject {
    Q_OBJECT
public:
    explicit LiveEquilibrator(ModelSession* session, QObject* parent = nullptr);
    // Stops the worker and waits for it (at most one equilibrium in progress).
    ~LiveEquilibrator() override;

    bool isEnabled() const { return enabled_; }
    // On: starts the worker. Off: drops what is pending and joins the worker; results still
    // on their way are ignored.
    void setEnabled(bool on);

    // Asks for the equilibrium of the session's current state, to be merged into the undo
    // step `mergeKey` names. Does nothing when disabled, when no model is open, when a run
    // has the Simulation, or when the top undo step is not that edit (it changed nothing).
    void request(const QString& mergeKey);

    // Counters (since construction): requests accepted, equilibria the worker computed,
    // results written into the Document (or reported infeasible), results dropped as stale.
    quint64 requestCount() const { return requested_; }
    quint64 computedCount() const { return computed_.load(); }
    quint64 appliedCount() const { return applied_; }
    quint64 droppedCount() const { return dropped_; }
    // True when no request waits or is being computed and no result is on its way.
    bool idle() const;
    // The status bar's line for the last result applied ("" before the first).
    const QString& summary() const { return summary_; }
    // Milliseconds from the newest request to its result being applied (NaN before one).
    double lastLatencyMs() const { return lastLatencyMs_; }
    // The worker's time for that result: its Simulation, F6 and the stability analysis.
    double lastWorkerMs() const { return lastWorkerMs_; }

    // For tests: while held the worker takes no new request (so a burst can be made to
    // queue up deterministically); releasing lets it take the newest.
    void holdWorker(bool held);

    // The one-line summary of an equilibration and its stability analysis.
    static QString formatSummary(const analysis::EquilibrationResult& equilibrium,
                                 const analysis::StabilityReport* stability);

signals:
    // A result was applied: the equilibrium is in the Document (or it was infeasible and
    // nothing changed); `summary` is one line for the status bar.
    void resultApplied(const QString& summary);
    void stabilityAnalysed(const analysis::StabilityReport& report);

private:
    struct Request {
        quint64 version = 0;
        std::shared_ptr<const model::Model> model;
        std::vector<double> positions;
    };
    void start();
    void stop();
    void invalidate();
    // The worker thread's loop.
    void work();
    // On the GUI thread: applies a result, or drops it as stale.
    void deliver(const std::shared_ptr<LiveResult>& result);
    const QUndoCommand* topCommand() const;

    ModelSession* session_;
    bool enabled_ = false;
    // The newest request, as the GUI thread knows it.
    quint64 version_ = 0;
    QString mergeKey_;
    quint64 generation_ = 0;
    int undoIndex_ = -1;
    const QUndoCommand* undoTop_ = nullptr;
    std::chrono::steady_clock::time_point requestedAt_;
    quint64 requested_ = 0, applied_ = 0, dropped_ = 0;
    QString summary_;
    double lastLatencyMs_, lastWorkerMs_;

    std::thread thread_;
    mutable std::mutex mutex_;  // guards pending_, busy_, stop_, held_, inFlight_
    std::condition_variable wake_;
    std::optional<Request> pending_;
    bool busy_ = false, stop_ = false, held_ = false;
    int inFlight_ = 0;  // results posted to the GUI thread, not yet delivered
    std::atomic<quint64> computed_{0};
};

}  // namespace sinew::gui
