#include "SimulationController.h"

#include <QDateTime>
#include <QThread>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "ModelSession.h"
#include "sinew/dynamics/ResponseSummary.h"
#include "sinew/dynamics/RunSummary.h"

namespace sinew::gui {

namespace {

std::vector<double> toVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// What `sinew simulate FILE` prints for a run, for the log window (with the reason first
// when it did not complete, and the response to the perturbations after it, when the model
// has any).
QString runSummary(const QString& file, const dynamics::SimulationResult& result,
                   const dynamics::SimulationSettings& settings, const dynamics::Simulation& sim) {
    QString text;
    if (result.status != dynamics::RunStatus::Completed && !result.message.empty())
        text = file + ": " + (result.status == dynamics::RunStatus::Failed ? "error: " : "") +
               QString::fromStdString(result.message) + "\n";
    text += QString::fromStdString(
        dynamics::formatRunSummary(file.toStdString(), result, settings, sim));
    if (!sim.model().perturbations.empty() && !result.samples.empty())
        text += "\n" + QString::fromStdString(dynamics::formatResponseSummary(
                           dynamics::summarizeResponse(sim, result.samples)));
    return text;
}

}  // namespace

SimulationController::SimulationController(ModelSession* session, QObject* parent)
    : QObject(parent), session_(session) {
    // Any change of Document or Simulation first stops a run (direct: before the change).
    connect(session_, &ModelSession::aboutToChange, this, &SimulationController::onAboutToChange,
            Qt::DirectConnection);
    connect(session_, &ModelSession::simulationRebuilt, this,
            &SimulationController::onSimulationRebuilt);
    // After simulationRebuilt (which clears the samples): a file brings its own.
    connect(session_, &ModelSession::modelReplaced, this,
            [this] { loadDocumentRecording(); });
}

SimulationController::~SimulationController() { stop(); }

double SimulationController::time() const { return session_->time(); }

double SimulationController::duration() const {
    const auto* m = session_->model();
    return m ? m->parameters.simulationDuration : 0;
}

dynamics::SimulationSettings SimulationController::settings() const {
    const auto* m = session_->model();
    return m ? dynamics::settingsFrom(m->parameters) : dynamics::SimulationSettings{};
}

dynamics::Recording SimulationController::recording() const {
    if (!session_->model()) return {};
    return dynamics::makeRecording(*session_->model(), samples_);
}

void SimulationController::setState(State s) {
    if (s == state_) return;
    state_ = s;
    emit stateChanged(s);
}

void SimulationController::onAboutToChange() {
    const bool running = isRunning();
    stop();
    if (running) interruptedAt_ = time();
}

bool SimulationController::samplesFit() const {
    const dynamics::Simulation* sim = session_->simulation();
    if (!sim) return false;
    for (const dynamics::Sample& s : samples_)
        if (s.positions.size() != sim->dofCount() || s.velocities.size() != sim->dofCount() ||
            s.forces.size() != sim->muscleCount() || s.activations.size() != sim->muscleCount())
            return false;
    return true;
}

void SimulationController::clearSamples() {
    if (samples_.size() > 1 && !fromDocument_) {  // (a file's own samples stay in the file)
        pastRuns_.push_front({std::move(samples_), recordDofs_, recordMuscles_, recordNeurons_});
        while (static_cast<int>(pastRuns_.size()) > kPastRuns) pastRuns_.pop_back();
        emit pastRunsChanged();
    }
    samples_.clear();
    shown_ = -1;
}

void SimulationController::recordNames() {
    recordDofs_.clear();
    recordMuscles_.clear();
    recordNeurons_.clear();
    const model::Model* m = session_->model();
    if (!m) return;
    for (const auto& ref : m->dofOrder()) recordDofs_.push_back(m->dof(ref).name);  // state order
    for (const auto& mu : m->muscles) recordMuscles_.push_back(mu.name);
    for (const auto& n : m->neurons) recordNeurons_.push_back(n.name);
}

void SimulationController::onSimulationRebuilt() {
    // A new Model (an edit, undo, reset) at the Document's state. The samples stay while
    // they belong to this file and fit its DOFs and muscles.
    stopReplay();
    const bool sameFile = generation_ == session_->modelGeneration();
    generation_ = session_->modelGeneration();
    if (!sameFile) {  // another file: nothing of the last one's applies
        samples_.clear();
        if (!pastRuns_.empty()) {
            pastRuns_.clear();
            emit pastRunsChanged();
        }
    } else if (!samples_.empty() && !samplesFit()) {
        emit logMessage(
            tr("the %1 samples on the timeline do not fit the edited model (its degrees "
               "of freedom or muscles changed); they are dropped")
                .arg(samples_.size()));
        clearSamples();
    }
    shown_ = -1;  // the Document's state is none of them
    target_ = 0;
    setState(State::Idle);
    emit samplesChanged();
    emit sampleShown(shown_);
    emit timeChanged(time());
    emit progress(0);
    if (interruptedAt_ >= 0 && sameFile && session_->hasModel()) {
        const int n = static_cast<int>(samples_.size());
        emit logMessage(
            tr("the edit stopped the run at t = %1 s; its %2 samples stay on the timeline "
               "until the next run (Reset clears them); the model is at the file's state, "
               "t = %3 s")
                .arg(interruptedAt_)
                .arg(n)
                .arg(time()));
        emit runStoppedByEdit(interruptedAt_, n);
    }
    interruptedAt_ = -1;
}

bool SimulationController::showRunStart() {
    stop();
    if (runFromDocument_) {
        if (session_->atDocumentState()) return true;
        session_->resetSimulation();  // keeps the samples (simulationRebuilt)
        return session_->atDocumentState();
    }
    for (int i = 0; i < static_cast<int>(samples_.size()); ++i)
        if (std::abs(samples_[i].time - runOrigin_) < 1e-12) {
            showSample(i);
            return shown_ == i;
        }
    return false;
}

bool SimulationController::loadDocumentRecording() {
    const io::Document* doc = session_->document();
    const model::Model* m = session_->model();
    if (!doc || !m || isRunning()) return false;
    dynamics::Recording rec;
    std::string why;
    if (!dynamics::readDynamic(*doc, rec, &why)) {
        if (doc->root() && io::firstChild(doc->root(), "Dynamic"))  // one, but unusable
            emit logMessage(tr("%1: warning: the samples in <Dynamic> cannot be shown: %2")
                                .arg(session_->filePath(), QString::fromStdString(why)));
        return false;
    }
    std::vector<dynamics::Sample> samples;
    if (!dynamics::samplesFromRecording(*m, rec, samples, &why)) {
        emit logMessage(tr("%1: warning: the samples in <Dynamic> do not fit this model (%2); "
                           "they stay in the file but cannot be shown")
                            .arg(session_->filePath(), QString::fromStdString(why)));
        return false;
    }
    if (samples.empty()) return false;
    recordNames();
    samples_ = std::move(samples);
    fromDocument_ = true;
    shown_ = -1;
    // The Document's state is where the recorded run started: show that sample.
    const double t = time();
    for (int i = 0; i < static_cast<int>(samples_.size()); ++i)
        if (std::abs(samples_[i].time - t) < 1e-12) shown_ = i;
    setState(State::Finished);
    emit samplesChanged();
    emit sampleShown(shown_);
    emit logMessage(tr("%1: %2 samples from t = %3 s to %4 s; drag the timeline or Replay "
                       "(Shift+F5) to show them")
                        .arg(session_->filePath())
                        .arg(samples_.size())
                        .arg(samples_.front().time)
                        .arg(samples_.back().time));
    return true;
}

void SimulationController::showSample(int index) {
    dynamics::Simulation* sim = session_->simulation();
    if (!sim || isRunning() || index < 0 || index >= static_cast<int>(samples_.size())) return;
    const dynamics::Sample& s = samples_[index];
    if (s.positions.size() != sim->dofCount() || s.velocities.size() != sim->dofCount()) return;
    for (int i = 0; i < sim->dofCount(); ++i) {
        sim->setPosition(i, s.positions[i]);
        sim->setVelocity(i, s.velocities[i]);
    }
    sim->setTime(s.time);
    sim->showRecordedPush(s.pushForce, s.pushPoint);  // the replay draws the push it recorded
    shown_ = index;
    session_->simulationStateChanged();
    if (state_ == State::Idle) setState(State::Finished);
    emit sampleShown(index);
    emit timeChanged(time());
}

bool SimulationController::push(int body, const Eigen::Vector3d& station,
                                const Eigen::Vector3d& target) {
    if (!isRunning() || !running_) return false;
    push_ = dynamics::Simulation::Push{body, station, target};
    running_->requestPush(push_);  // thread-safe: the worker takes it at its next interval
    return true;
}

void SimulationController::endPush() {
    push_.reset();
    if (running_) running_->requestPush(std::nullopt);
}

double SimulationController::shownPushForce() const {
    if (shown_ < 0 || shown_ >= static_cast<int>(samples_.size())) return 0;
    return samples_[shown_].pushForce.norm();
}

void SimulationController::replay() {
    if (isRunning() || isReplaying() || samples_.size() < 2) return;
    if (shown_ < 0 || shown_ >= static_cast<int>(samples_.size()) - 1) showSample(0);
    if (shown_ < 0) return;  // the samples do not fit the Simulation
    replayFromTime_ = samples_[shown_].time;
    replayStartMs_ = QDateTime::currentMSecsSinceEpoch();
    replayTimer_ = new QTimer(this);
    replayTimer_->setInterval(16);  // about one frame
    connect(replayTimer_, &QTimer::timeout, this, &SimulationController::replayTick);
    replayTimer_->start();
    emit stateChanged(state_);  // the actions follow isReplaying()
}

void SimulationController::replayTick() {
    const int last = static_cast<int>(samples_.size()) - 1;
    int next = shown_ + 1;
    if (realTime_) {  // the last sample whose time has come
        const double due =
            replayFromTime_ + 1e-3 * static_cast<double>(QDateTime::currentMSecsSinceEpoch() - replayStartMs_);
        next = shown_;
        while (next < last && samples_[next + 1].time <= due) ++next;
    }
    if (next > shown_) showSample(std::min(next, last));
    if (shown_ >= last) stopReplay();
}

void SimulationController::stopReplay() {
    if (!replayTimer_) return;
    replayTimer_->stop();
    replayTimer_->deleteLater();
    replayTimer_ = nullptr;
    emit stateChanged(state_);
}

void SimulationController::addSample(const dynamics::Sample& sample) {
    // A continued run starts with the state the previous one ended on: that one is there.
    if (!samples_.empty() && std::abs(samples_.back().time - sample.time) < 1e-12) return;
    samples_.push_back(sample);
}

void SimulationController::showLatestSample() {
    shown_ = static_cast<int>(samples_.size()) - 1;
    emit samplesChanged();
    emit sampleShown(shown_);
}

void SimulationController::dropSamplesAfterShown() {
    const int n = static_cast<int>(samples_.size());
    if (n > 0 && shown_ < 0) {  // the state is none of them: a new run starts a new record
        emit logMessage(tr("the %1 samples shown before are dropped: the run starts from another state")
                            .arg(n));
        clearSamples();
        emit samplesChanged();
        return;
    }
    if (shown_ >= n - 1) return;
    emit logMessage(tr("continuing from t = %1 s: the %2 later samples are dropped")
                        .arg(samples_[shown_].time)
                        .arg(n - 1 - shown_));
    samples_.resize(shown_ + 1);
    emit samplesChanged();
}

void SimulationController::run() {
    stopReplay();
    if (isRunning() || !session_->simulation()) return;
    const double t = time();
    if (state_ == State::Idle || state_ == State::Finished || target_ <= t + 1e-12)
        target_ = t + duration();
    start(target_ - t, realTime_);
}

void SimulationController::pause() {
    stopReplay();
    stop();
}

void SimulationController::start(double duration, bool paced) {
    const bool atDocument = session_->atDocumentState();
    std::unique_ptr<dynamics::Simulation> sim = session_->borrowSimulation();
    if (!sim) return;
    if (state_ != State::Paused) {  // a new run, not one continued after Pause
        runFromDocument_ = atDocument;
        runOrigin_ = sim->time();
    }
    dropSamplesAfterShown();
    if (samples_.empty()) recordNames();
    fromDocument_ = false;
    running_ = std::move(sim);
    running_->requestPush(push_);  // a mouse still pushing when Run continues a paused run
    interruptedAt_ = -1;
    dynamics::SimulationSettings s = settings();
    s.duration = duration;
    runSettings_ = s;
    runStart_ = running_->time();
    runEnd_ = runStart_ + duration;
    stopFlag_ = false;
    result_ = {};
    dynamics::Simulation* worker = running_.get();
    const dynamics::Simulator simulator(s);
    thread_ = QThread::create([this, worker, simulator, paced] {
        const auto wallStart = std::chrono::steady_clock::now();
        const double t0 = worker->time();
        result_ = simulator.run(*worker, &stopFlag_, [&](const dynamics::Sample& sample) {
            if (paced) {  // real time: wait until the wall clock catches up, stoppably
                const auto due = wallStart + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                 std::chrono::duration<double>(sample.time - t0));
                while (!stopFlag_ && std::chrono::steady_clock::now() < due)
                    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
                        due - std::chrono::steady_clock::now(), std::chrono::milliseconds(10)));
            }
            bool post = false;
            {
                std::lock_guard lock(mutex_);
                pending_.push_back({sample, worker->snapshot()});
                post = !posted_;
                posted_ = true;
            }
            if (post) QMetaObject::invokeMethod(this, [this] { deliver(); }, Qt::QueuedConnection);
        });
    });
    thread_->setObjectName(QStringLiteral("sinew-simulation"));
    QThread* t = thread_;
    connect(thread_, &QThread::finished, this, [this, t] {
        if (thread_ == t) finish();
    });
    setState(State::Running);
    emit progress(0);
    thread_->start();
}

void SimulationController::deliver() {
    std::vector<Pending> batch;
    {
        std::lock_guard lock(mutex_);
        batch.swap(pending_);
        posted_ = false;
    }
    if (batch.empty()) return;
    for (const Pending& p : batch) addSample(p.sample);
    showLatestSample();
    const Pending& last = batch.back();
    session_->showLiveState(last.snapshot, toVector(last.sample.positions),
                            toVector(last.sample.velocities));
    emit timeChanged(last.sample.time);
    const double span = runEnd_ - runStart_;
    emit progress(span > 0 ? std::clamp((last.sample.time - runStart_) / span, 0.0, 1.0) : 1.0);
}

void SimulationController::stop() {
    stopReplay();  // also before any change of the Document or the Simulation
    if (!thread_) return;
    stopFlag_ = true;
    finish();
}

void SimulationController::finish() {
    if (!thread_) return;
    thread_->wait();
    thread_->deleteLater();
    thread_ = nullptr;
    deliver();
    lastStatus_ = result_.status;
    running_->requestPush(std::nullopt);  // no push waits in the Simulation between runs
    session_->returnSimulation(std::move(running_));
    const dynamics::SimulationResult& r = result_;
    if (const dynamics::Simulation* sim = session_->simulation())
        emit logMessage(runSummary(session_->filePath(), r, runSettings_, *sim));
    setState(r.status == dynamics::RunStatus::Stopped ? State::Paused : State::Finished);
    emit timeChanged(time());
    emit progress(r.status == dynamics::RunStatus::Stopped
                      ? std::clamp((time() - runStart_) / std::max(runEnd_ - runStart_, 1e-300), 0.0, 1.0)
                      : 1.0);
}

void SimulationController::step() {
    stopReplay();
    if (isRunning()) return;
    dynamics::Simulation* sim = session_->simulation();
    if (!sim) return;
    dropSamplesAfterShown();
    if (samples_.empty()) recordNames();
    fromDocument_ = false;
    const double t = time();
    if (state_ == State::Idle || state_ == State::Finished || target_ <= t + 1e-12)
        target_ = t + duration();
    dynamics::SimulationSettings s = settings();
    s.duration = std::min(s.outputInterval, target_ - t);
    const dynamics::SimulationResult r = dynamics::Simulator(s).run(*sim);
    for (const auto& sample : r.samples) addSample(sample);
    showLatestSample();
    lastStatus_ = r.status;
    if (r.status == dynamics::RunStatus::Failed)
        emit logMessage(runSummary(session_->filePath(), r, s, *sim));
    session_->simulationStateChanged();
    setState(r.status == dynamics::RunStatus::Failed || time() >= target_ - 1e-12 ? State::Finished
                                                                                  : State::Paused);
    emit timeChanged(time());
}

void SimulationController::reset() {
    stopReplay();
    stop();
    clearSamples();
    if (session_->atDocumentState())
        onSimulationRebuilt();
    else
        session_->resetSimulation();  // emits simulationRebuilt
    // An unedited .nmco keeps its samples.
    if (!session_->isModified()) loadDocumentRecording();
}

}  // namespace sinew::gui
