#pragma once
// Runs simulations of the session's model on a worker thread: run, pause, step, reset. The
// worker borrows the session's Simulation for the run and reports every sample; the view
// shows the latest one (paced to real time unless that is switched off), so the window stays
// responsive. Reset restores the state the Document holds (the state before the run).
//
// The samples (those of the runs since the last reset, or those of an opened file's
// <Dynamic> element) can be shown one by one (the timeline) or replayed: showing a sample
// puts the Simulation in that sample's state, so every tool (F6, stability, screenshots)
// works on what is shown, and a run from there drops the samples after it. An edit of the
// model stops a run and puts the model at the Document's state, but the samples stay (while
// they fit the model) until Reset or the next run from another state.
#include <QObject>
#include <QString>
#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "sinew/dynamics/Recording.h"
#include "sinew/dynamics/Simulator.h"

class QThread;
class QTimer;

namespace sinew::gui {

class ModelSession;

class SimulationController : public QObject {
    Q_OBJECT
public:
    enum class State {
        Idle,      // at the Document's state
        Running,   // a worker is integrating
        Paused,    // stopped part way; run continues to the end of the duration
        Finished,  // the duration is done (or the run failed); run continues for another
    };
    Q_ENUM(State)

    explicit SimulationController(ModelSession* session, QObject* parent = nullptr);
    ~SimulationController() override;

    State state() const { return state_; }
    bool isRunning() const { return state_ == State::Running; }
    // Simulated time of the state shown.
    double time() const;
    // Parameters/SimulationDuration of the model (s).
    double duration() const;
    // On: samples are shown no faster than simulated time passes. Off: as fast as computed.
    void setRealTime(bool on) { realTime_ = on; }
    bool realTime() const { return realTime_; }

    // Every sample since the last reset (the first is the state the run started from).
    const std::vector<dynamics::Sample>& samples() const { return samples_; }
    dynamics::Recording recording() const;
    // The last run's status and message.
    dynamics::RunStatus lastStatus() const { return lastStatus_; }
    // Index into samples() of the state shown, -1 when it is none of them.
    int shownSample() const { return shown_; }
    bool isReplaying() const { return replayTimer_ != nullptr; }
    // Takes the samples of the Document's <Dynamic> element (an .nmco file), when it has
    // one that fits the model; says in the log what it did. False when there were none.
    bool loadDocumentRecording();
    // The records before the current one (each the samples of the runs between two resets),
    // newest first, at most kPastRuns, with the names of the DOFs and muscles their columns
    // hold (plots overlay them for comparison). Another file clears them.
    struct PastRun {
        std::vector<dynamics::Sample> samples;
        std::vector<std::string> dofs, muscles, neurons;
    };
    static constexpr int kPastRuns = 3;
    const std::deque<PastRun>& pastRuns() const { return pastRuns_; }
    // Simulated time the current (or last) run started from (before any Pause).
    double runStartTime() const { return runOrigin_; }
    // Puts the model back in the state the last run started from (stopping it): the
    // Document's state when it started there, else that sample. False when there is none.
    bool showRunStart();

    // The mouse push (Ctrl+drag in the 3-D view): while a run goes on, a spring from
    // `station` (body frame, m) of `body` (Model::bodies index) to `target` (global, m);
    // see Simulation::requestPush. It acts from the next output interval and is recorded in
    // the samples. False (and nothing happens) when no run goes on.
    bool push(int body, const Eigen::Vector3d& station, const Eigen::Vector3d& target);
    void endPush();
    bool isPushing() const { return push_.has_value(); }
    // |F| (N) of the mouse push in the sample shown, 0 when none acted there.
    double shownPushForce() const;

public slots:
    void run();
    void pause();
    // Integrates one output interval (synchronously).
    void step();
    void reset();
    // Stops a replay, and a running worker, waiting for it (the Simulation returns to the
    // session).
    void stop();
    // Puts the Simulation in the state of samples()[index] (not while running).
    void showSample(int index);
    // Shows the samples from the one shown to the last, paced by simulated time when real
    // time is on, else one per frame. Pause stops it.
    void replay();
    void stopReplay();

signals:
    void stateChanged(sinew::gui::SimulationController::State state);
    void timeChanged(double time);
    // Fraction (0..1) of the current run done.
    void progress(double fraction);
    void logMessage(const QString& text);
    // samples() changed (a run added some, a reset cleared them, a file brought some).
    void samplesChanged();
    void sampleShown(int index);
    // An edit stopped a run at simulated time `time`; its `samples` stay on the timeline and
    // the model is at the Document's state.
    void runStoppedByEdit(double time, int samples);
    void pastRunsChanged();

private:
    struct Pending {
        dynamics::Sample sample;
        dynamics::Snapshot snapshot;
    };
    dynamics::SimulationSettings settings() const;
    void start(double duration, bool paced);
    void deliver();            // GUI thread: shows what the worker produced
    void finish();             // GUI thread: the worker is done
    void setState(State s);
    void onSimulationRebuilt();
    void onAboutToChange();
    // The samples as the Simulation of the session can show them (sizes match).
    bool samplesFit() const;
    // Ends the current record: kept among the past runs when it has more than one sample.
    void clearSamples();
    void recordNames();  // the names of the columns samples_ is about to hold
    void replayTick();
    void addSample(const dynamics::Sample& sample);  // a run's, in time order
    void showLatestSample();  // the state shown is the last sample (after a run's batch)
    // Before a run or step from a sample that is not the last: drops the later ones.
    void dropSamplesAfterShown();

    ModelSession* session_;
    State state_ = State::Idle;
    bool realTime_ = true;
    std::vector<dynamics::Sample> samples_;
    dynamics::RunStatus lastStatus_ = dynamics::RunStatus::Completed;
    int shown_ = -1;
    std::vector<std::string> recordDofs_, recordMuscles_, recordNeurons_;  // samples_' columns
    std::deque<PastRun> pastRuns_;
    bool fromDocument_ = false;     // samples_ are the Document's <Dynamic> ones, unextended
    quint64 generation_ = 0;        // ModelSession::modelGeneration() the samples belong to
    double interruptedAt_ = -1;     // >= 0: a change of the model stopped the run there
    bool runFromDocument_ = false;  // the last run started at the Document's state
    double runOrigin_ = 0;          // and at this simulated time

    // The replay in progress.
    QTimer* replayTimer_ = nullptr;
    double replayFromTime_ = 0;      // simulated time where it started
    qint64 replayStartMs_ = 0;       // wall clock (ms since epoch) when it started

    std::optional<dynamics::Simulation::Push> push_;  // while the mouse pushes

    // The run in progress.
    QThread* thread_ = nullptr;
    std::unique_ptr<dynamics::Simulation> running_;
    std::atomic<bool> stopFlag_{false};
    dynamics::SimulationResult result_;
    dynamics::SimulationSettings runSettings_;
    double runStart_ = 0, runEnd_ = 0;  // simulated times
    double target_ = 0;                 // where a paused run continues to
    std::mutex mutex_;                  // guards pending_ and posted_
    std::vector<Pending> pending_;
    bool posted_ = false;
};

}  // namespace sinew::gui
