#pragma once
// The non-widget core of the application: the Document being edited (the source of truth),
// the Model compiled from it, the Simulation built from that Model, and the undo stack of
// Document snapshots. Widgets observe it through its signals and change the model only
// through applyEdit() (or undo/redo), so every model change is one undoable command that a
// save keeps.
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Snapshot.h"
#include "sinew/io/Document.h"
#include "sinew/model/Diagnostic.h"
#include "sinew/model/Model.h"

namespace sinew::gui {

class ModelSession : public QObject {
    Q_OBJECT
public:
    explicit ModelSession(QObject* parent = nullptr);
    ~ModelSession() override;

    bool hasModel() const { return doc_ != nullptr; }
    // The live Document (null when no file is open). Edit it only through applyEdit().
    const io::Document* document() const { return doc_.get(); }
    // The Model compiled from the Document.
    const model::Model* model() const { return model_ ? &*model_ : nullptr; }
    // The Simulation (null when no file is open or while a worker thread has borrowed it).
    dynamics::Simulation* simulation() { return sim_.get(); }
    QString filePath() const;
    // The file name, or "untitled".
    QString displayName() const;
    QUndoStack* undoStack() { return &undo_; }
    bool isModified() const { return hasModel() && !undo_.isClean(); }
    // Changes whenever a file is opened or closed (not on edits): what was computed for the
    // model before (samples, plots) belongs to another one when it differs.
    quint64 modelGeneration() const { return generation_; }

    // Loads and compiles path. A file that fails shows its diagnostics in the log and leaves
    // the current model open (returns false). `mayReplace` (optional) is asked once the file
    // has loaded, before it replaces the current model (e.g. about unsaved changes); false
    // keeps the current model.
    // *error (optional) receives the diagnostics of a file that failed ("" when the user
    // declined the replacement).
    bool open(const QString& path, const std::function<bool()>& mayReplace = {},
              QString* error = nullptr);
    // Writes the Document atomically to path (empty: the current file). Marks it unmodified.
    bool save(const QString& path, QString* error);
    void close();

    // Changes the Document as one undoable command named `label` ("Set EquilibrationType").
    // `change` edits the Document in place and returns false when it has nothing to edit (an
    // unknown name). The edited Document is compiled; when it has errors the edit is undone,
    // the diagnostics go to *error (and the log), and false is returned. An edit that leaves
    // the file text unchanged pushes nothing. Consecutive edits with the same non-empty
    // `mergeKey` merge into one undo step (slider drags).
    bool applyEdit(const QString& label, const std::function<bool(io::Document&)>& change,
                   QString* error = nullptr, const QString& mergeKey = {});

    // Reports an edit that cannot be made (log and editRefused), as applyEdit does for one
    // that does not compile.
    void refuseEdit(const QString& label, const QString& why);

    // Called by the undo commands: makes the live Document equal to a snapshot.
    void restoreSnapshot(const std::shared_ptr<const io::Document>& snapshot);

    // --- the simulation state shown in the views ---
    // A worker thread takes the Simulation for a run and gives it back afterwards; while it
    // is away the view shows the states the worker reports through showLiveState().
    std::unique_ptr<dynamics::Simulation> borrowSimulation();
    void returnSimulation(std::unique_ptr<dynamics::Simulation> sim);
    bool simulationBorrowed() const { return hasModel() && !sim_; }
    void showLiveState(const dynamics::Snapshot& snapshot, const std::vector<double>& positions,
                       const std::vector<double>& velocities);
    // Rebuilds the Simulation from the Model: the Document's state (reset).
    void resetSimulation();
    // False once the Simulation has moved away from the state the Document holds.
    bool atDocumentState() const { return atDocumentState_; }
    // The simulation's state changed outside a run (e.g. after an equilibration).
    void simulationStateChanged();

    // What the 3-D view draws and the joint editor shows, in DOF state order.
    const dynamics::Snapshot& snapshot() const { return snapshot_; }
    const std::vector<double>& positions() const { return positions_; }
    const std::vector<double>& velocities() const { return velocities_; }
    double time() const { return snapshot_.time; }

signals:
    // The order in which these fire, call by call, is in docs/architecture.md ("ModelSession's
    // signals and their order"); tests/gui/SessionTest.cpp checks it.
    // A file was opened or closed: everything is new.
    void modelReplaced();
    // An edit, undo or redo changed the Document (and so the Model and the Simulation).
    // `structural` is true when elements were added or removed.
    void documentChanged(bool structural);
    // Elements of the live Document were just added or removed in place (an edit, undo or
    // redo), before it is compiled: views holding elements must drop them now. Followed by
    // documentChanged(true) (or editRefused).
    void structureChanged();
    // The drawn state changed (edit, simulation sample, reset).
    void stateChanged();
    // The Simulation was built afresh from the Model (open, edit, undo, reset): it is at the
    // Document's state, time 0.
    void simulationRebuilt();
    // Sent before the Document or the Simulation is replaced: a running simulation must stop
    // and give the Simulation back (connect with a direct connection).
    void aboutToChange();
    void filePathChanged(const QString& path);
    void modifiedChanged(bool modified);
    // An edit did not compile and was undone; `reason` holds the diagnostics
    // (file:line: error: ...).
    void editRefused(const QString& label, const QString& reason);
    // Text for the log window, as the CLI would print it.
    void logMessage(const QString& text);

private:
    // Compiles the live Document; on success installs Model and Simulation.
    bool rebuild(model::Diagnostics* diagnostics, QString* error);
    void refreshSnapshot();
    std::shared_ptr<const io::Document> takeSnapshot() const;

    std::unique_ptr<io::Document> doc_;
    std::shared_ptr<const io::Document> current_;  // a copy of doc_ as of the last command
    std::optional<model::Model> model_;
    std::unique_ptr<dynamics::Simulation> sim_;
    QUndoStack undo_;
    dynamics::Snapshot snapshot_;
    std::vector<double> positions_, velocities_;
    bool atDocumentState_ = true;
    quint64 generation_ = 0;
};

// Diagnostics as the CLI prints them: one "file:line: severity: message" per line.
QString formatDiagnostics(const model::Diagnostics& diagnostics, bool errorsOnly = false);

}  // namespace sinew::gui
