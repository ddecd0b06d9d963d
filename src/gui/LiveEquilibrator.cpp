#include "LiveEquilibrator.h"

#include <QUndoStack>
#include <limits>

#include "session/ModelSession.h"
#include "session/SnapshotCommand.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/dynamics/Simulation.h"

namespace sinew::gui {

LiveEquilibrator::LiveEquilibrator(ModelSession* session, QObject* parent)
    : QObject(parent),
      session_(session),
      lastLatencyMs_(std::numeric_limits<double>::quiet_NaN()),
      lastWorkerMs_(std::numeric_limits<double>::quiet_NaN()) {
    setObjectName(QStringLiteral("LiveEquilibrator"));
    // Another file, or none: what is on its way belongs to the old model.
    connect(session_, &ModelSession::modelReplaced, this, &LiveEquilibrator::invalidate);
}

LiveEquilibrator::~LiveEquilibrator() { stop(); }

void LiveEquilibrator::setEnabled(bool on) {
    if (on == enabled_) return;
    enabled_ = on;
    if (on) {
        start();
    } else {
        invalidate();
        stop();
    }
}

void LiveEquilibrator::start() {
    if (thread_.joinable()) return;
    {
        const std::lock_guard lock(mutex_);
        stop_ = false;
    }
    thread_ = std::thread([this] { work(); });
}

void LiveEquilibrator::stop() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
        pending_.reset();
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void LiveEquilibrator::invalidate() {
    ++version_;  // every result on its way is now stale
    const std::lock_guard lock(mutex_);
    pending_.reset();
}

void LiveEquilibrator::holdWorker(bool held) {
    {
        const std::lock_guard lock(mutex_);
        held_ = held;
    }
    wake_.notify_all();
}

bool LiveEquilibrator::idle() const {
    const std::lock_guard lock(mutex_);
    return !pending_ && !busy_ && inFlight_ == 0;
}

const QUndoCommand* LiveEquilibrator::topCommand() const {
    QUndoStack* stack = session_->undoStack();
    return stack->index() > 0 ? stack->command(stack->index() - 1) : nullptr;
}

void LiveEquilibrator::request(const QString& mergeKey) {
    if (!enabled_ || !session_->hasModel() || session_->simulationBorrowed() ||
        !session_->atDocumentState())
        return;
    // Only an edit that is on the undo stack: the equilibrium merges into it.
    const auto* top = dynamic_cast<const SnapshotCommand*>(topCommand());
    if (!top || mergeKey.isEmpty() || top->mergeKey() != mergeKey) return;
    Request r;
    r.version = ++version_;
    r.model = std::make_shared<const model::Model>(*session_->model());
    r.positions = session_->positions();
    mergeKey_ = mergeKey;
    generation_ = session_->modelGeneration();
    undoIndex_ = session_->undoStack()->index();
    undoTop_ = top;
    requestedAt_ = std::chrono::steady_clock::now();
    ++requested_;
    {
        const std::lock_guard lock(mutex_);
        pending_ = std::move(r);  // a request still waiting is replaced: the newest wins
    }
    wake_.notify_all();
}

void LiveEquilibrator::work() {
    for (;;) {
        Request r;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return stop_ || (pending_ && !held_); });
            if (stop_) return;
            r = std::move(*pending_);
            pending_.reset();
            busy_ = true;
        }
        const auto t0 = std::chrono::steady_clock::now();
        auto result = std::make_shared<LiveResult>();
        result->version = r.version;
        result->positions = r.positions;
        // The worker's own Simulation, built from the request's Model: at the Document's
        // state, exactly the Simulation F6 would equilibrate on the GUI thread.
        model::Diagnostics diagnostics;
        std::unique_ptr<dynamics::Simulation> sim = dynamics::makeSimulation(*r.model, diagnostics);
        if (!sim) {
            result->error = formatDiagnostics(diagnostics, /*errorsOnly=*/true);
        } else {
            result->equilibrium = analysis::equilibrate(*sim);
            if (result->equilibrium.solved()) result->stability = analysis::analyzeStability(*sim);
        }
        result->seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++computed_;
        const std::lock_guard lock(mutex_);
        busy_ = false;
        if (stop_) return;  // the receiver may be going away: post nothing more
        ++inFlight_;
        QMetaObject::invokeMethod(
            this, [this, result] { deliver(result); }, Qt::QueuedConnection);
    }
}

void LiveEquilibrator::deliver(const std::shared_ptr<LiveResult>& result) {
    {
        const std::lock_guard lock(mutex_);
        --inFlight_;
    }
    // Stale: a newer posture was asked for, or the Document moved on since (another edit,
    // an undo, a run, another file). The newest request's own result will follow, if any.
    if (!enabled_ || result->version != version_ || !session_->hasModel() ||
        session_->modelGeneration() != generation_ || session_->simulationBorrowed() ||
        !session_->atDocumentState() || session_->undoStack()->index() != undoIndex_ ||
        topCommand() != undoTop_) {
        ++dropped_;
        return;
    }
    const analysis::EquilibrationResult& r = result->equilibrium;
    QString line;
    if (!result->error.isEmpty()) {
        line = tr("Not equilibrated: %1").arg(result->error.section('\n', 0, 0));
    } else if (!r.solved()) {
        // The message's first sentence carries its verdict ("Infeasible: ...").
        line = tr("Not equilibrated. %1").arg(QString::fromStdString(r.message).section('.', 0, 0));
    } else {
        QString error;
        const bool ok = session_->applyEdit(
            tr("Equilibrate"),
            [&r](io::Document& doc) { return analysis::writeEquilibrium(r, doc); }, &error,
            mergeKey_);
        if (!ok) {
            line = tr("Not equilibrated: the equilibrium could not be stored: %1")
                       .arg(error.section('\n', 0, 0));
        } else {
            line = formatSummary(r, result->stability ? &*result->stability : nullptr);
            // The merged step is the top one still: a later result of this drag merges too.
            undoIndex_ = session_->undoStack()->index();
            undoTop_ = topCommand();
        }
    }
    ++applied_;
    lastLatencyMs_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - requestedAt_)
            .count();
    lastWorkerMs_ = result->seconds * 1e3;
    summary_ = line;
    if (result->stability) emit stabilityAnalysed(*result->stability);
    emit resultApplied(line);
}

QString LiveEquilibrator::formatSummary(const analysis::EquilibrationResult& e,
                                        const analysis::StabilityReport* s) {
    QString line = tr("Equilibrated: f = %1").arg(e.f, 0, 'g', 4);
    if (!s) return line;
    const int unstable = s->unstableModeCount();
    line += unstable == 0   ? tr(", stable")
            : unstable == 1 ? tr(", 1 unstable mode")
                            : tr(", %1 unstable modes").arg(unstable);
    if (!s->modes.empty()) line += tr(", max Re λ = %1 1/s").arg(s->rightmostRealPart(), 0, 'f', 3);
    return line;
}

}  // namespace sinew::gui
