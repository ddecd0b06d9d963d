#include "ModelSession.h"

#include <QFileInfo>
#include <utility>

#include "DocumentSync.h"
#include "SnapshotCommand.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/model/Compiler.h"

namespace sinew::gui {

QString formatDiagnostics(const model::Diagnostics& diagnostics, bool errorsOnly) {
    QString out;
    for (const auto& d : diagnostics.items()) {
        if (errorsOnly && d.severity != model::Severity::Error) continue;
        if (!out.isEmpty()) out += '\n';
        out += QString::fromStdString(d.format());
    }
    return out;
}

namespace {

QString summary(const model::Model& m) {
    int dofs = 0, locked = 0;
    for (const auto& b : m.bodies)
        for (const auto& d : b.dofs) {
            ++dofs;
            locked += d.locked;
        }
    return QStringLiteral("%1: OK: %2 bodies, %3 DOFs (%4 unlocked), %5 muscles, %6 neurons, "
                          "%7 splines")
        .arg(QString::fromStdString(m.file))
        .arg(m.bodies.size())
        .arg(dofs)
        .arg(dofs - locked)
        .arg(m.muscles.size())
        .arg(m.neurons.size())
        .arg(m.splines.size());
}

}  // namespace

ModelSession::ModelSession(QObject* parent) : QObject(parent) {
    connect(&undo_, &QUndoStack::cleanChanged, this,
            [this](bool clean) { emit modifiedChanged(hasModel() && !clean); });
}

ModelSession::~ModelSession() {
    // The undo stack is destroyed after this body and emits cleanChanged as it clears: that
    // must not reach modifiedChanged, whose receivers (the main window) are being destroyed.
    disconnect(&undo_, nullptr, this, nullptr);
}

QString ModelSession::filePath() const {
    return doc_ ? QString::fromStdString(doc_->path()) : QString();
}

QString ModelSession::displayName() const {
    const QString path = filePath();
    return path.isEmpty() ? tr("untitled") : QFileInfo(path).fileName();
}

bool ModelSession::open(const QString& path, const std::function<bool()>& mayReplace,
                        QString* error) {
    if (error) error->clear();
    model::LoadedModel loaded = model::loadModel(path.toStdString());
    const QString diagnostics = formatDiagnostics(loaded.compiled.diagnostics);
    if (!loaded.compiled.ok() || !loaded.document) {
        if (error) *error = formatDiagnostics(loaded.compiled.diagnostics, /*errorsOnly=*/true);
        QString text = diagnostics;
        if (!text.isEmpty()) text += '\n';
        text += tr("%1: %2 error(s), %3 warning(s); not opened%4")
                    .arg(path)
                    .arg(loaded.compiled.diagnostics.errorCount())
                    .arg(loaded.compiled.diagnostics.warningCount())
                    .arg(hasModel() ? tr(", %1 stays open").arg(displayName()) : QString());
        emit logMessage(text);
        return false;
    }
    model::Diagnostics checks;
    std::unique_ptr<dynamics::Simulation> sim =
        dynamics::makeSimulation(*loaded.compiled.model, checks);
    if (!sim) {
        if (error) *error = formatDiagnostics(checks, /*errorsOnly=*/true);
        const QString stays = hasModel() ? tr(", %1 stays open").arg(displayName()) : QString();
        emit logMessage(tr("%1\n%2: the model cannot be simulated; not opened%3")
                            .arg(formatDiagnostics(checks), path, stays));
        return false;
    }
    if (mayReplace && !mayReplace()) return false;
    emit aboutToChange();
    // The old Document lives until every view has seen modelReplaced (they hold elements).
    const std::unique_ptr<io::Document> old = std::exchange(doc_, std::move(loaded.document));
    ++generation_;
    model_ = std::move(loaded.compiled.model);
    sim_ = std::move(sim);
    current_ = takeSnapshot();
    atDocumentState_ = true;
    undo_.clear();
    undo_.setClean();
    refreshSnapshot();
    emit simulationRebuilt();
    if (!diagnostics.isEmpty()) emit logMessage(diagnostics);
    emit logMessage(summary(*model_));
    emit modelReplaced();
    emit filePathChanged(filePath());
    emit modifiedChanged(false);
    emit stateChanged();
    return true;
}

bool ModelSession::save(const QString& path, QString* error) {
    if (!doc_) {
        if (error) *error = tr("no model is open");
        return false;
    }
    const std::string target = path.isEmpty() ? doc_->path() : path.toStdString();
    std::string why;
    if (!doc_->saveFile(target, &why)) {
        if (error) *error = QString::fromStdString(why);
        emit logMessage(tr("error: cannot save %1: %2")
                            .arg(QString::fromStdString(target), QString::fromStdString(why)));
        return false;
    }
    const bool renamed = target != doc_->path();
    doc_->setPath(target);
    if (model_) model_->file = target;
    undo_.setClean();
    emit logMessage(tr("Saved %1").arg(QString::fromStdString(target)));
    if (renamed) emit filePathChanged(filePath());
    emit modifiedChanged(false);
    return true;
}

void ModelSession::close() {
    if (!doc_) return;
    emit aboutToChange();
    undo_.clear();
    sim_.reset();
    model_.reset();
    const std::unique_ptr<io::Document> old = std::move(doc_);  // until modelReplaced is seen
    ++generation_;
    current_.reset();
    snapshot_ = {};
    positions_.clear();
    velocities_.clear();
    atDocumentState_ = true;
    emit simulationRebuilt();
    emit modelReplaced();
    emit filePathChanged({});
    emit modifiedChanged(false);
    emit stateChanged();
}

std::shared_ptr<const io::Document> ModelSession::takeSnapshot() const {
    auto copy = std::make_shared<io::Document>();
    copy->copyFrom(*doc_);
    return copy;
}

bool ModelSession::rebuild(model::Diagnostics* diagnostics, QString* error) {
    model::CompileResult compiled = model::compile(*doc_);
    if (diagnostics) *diagnostics = compiled.diagnostics;
    if (!compiled.ok()) {
        if (error) *error = formatDiagnostics(compiled.diagnostics, /*errorsOnly=*/true);
        return false;
    }
    model::Diagnostics checks;
    std::unique_ptr<dynamics::Simulation> sim = dynamics::makeSimulation(*compiled.model, checks);
    if (!sim) {
        if (diagnostics) diagnostics->append(checks);
        if (error) *error = formatDiagnostics(checks, /*errorsOnly=*/true);
        return false;
    }
    model_ = std::move(compiled.model);
    sim_ = std::move(sim);
    atDocumentState_ = true;
    refreshSnapshot();
    emit simulationRebuilt();
    return true;
}

namespace {

int countElements(const tinyxml2::XMLNode* n) {
    int count = 0;
    for (auto* c = n->FirstChildElement(); c; c = c->NextSiblingElement()) count += 1 + countElements(c);
    return count;
}

}  // namespace

void ModelSession::refuseEdit(const QString& label, const QString& why) {
    emit logMessage(tr("%1 refused:\n%2").arg(label, why));
    emit editRefused(label, why);
}

bool ModelSession::applyEdit(const QString& label,
                             const std::function<bool(io::Document&)>& change, QString* error,
                             const QString& mergeKey) {
    if (!doc_) {
        if (error) *error = tr("no model is open");
        return false;
    }
    emit aboutToChange();
    const std::string before = doc_->toString();
    const int elementsBefore = countElements(&doc_->xml());
    const bool changed = change(*doc_);
    // A structural edit adds or removes elements (detected by the element count). Views
    // holding elements must let go of removed ones before anything else runs.
    const bool structural = countElements(&doc_->xml()) != elementsBefore;
    if (structural) emit structureChanged();
    if (!changed) {
        if (syncTree(&doc_->xml(), &current_->xml())) {
            emit structureChanged();
            emit documentChanged(true);
        }
        if (error) *error = tr("%1: nothing to change").arg(label);
        return false;
    }
    if (doc_->toString() == before) return true;
    QString why;
    if (!rebuild(nullptr, &why)) {
        // Back to the last good Document, in place (the tree's pointers stay valid).
        if (syncTree(&doc_->xml(), &current_->xml())) {
            emit structureChanged();
            emit documentChanged(true);
        }
        if (error) *error = why;
        refuseEdit(label, why);
        return false;
    }
    auto previous = current_;  // the Document before the change (doc_ was kept equal to it)
    current_ = takeSnapshot();
    undo_.push(new SnapshotCommand(this, label, previous, current_, mergeKey));
    emit documentChanged(structural);
    emit stateChanged();
    return true;
}

void ModelSession::restoreSnapshot(const std::shared_ptr<const io::Document>& snapshot) {
    if (!doc_ || !snapshot) return;
    emit aboutToChange();
    const bool structural = syncTree(&doc_->xml(), &snapshot->xml());
    if (structural) emit structureChanged();
    current_ = snapshot;
    QString why;
    if (!rebuild(nullptr, &why)) emit logMessage(tr("error: %1").arg(why));
    emit documentChanged(structural);
    emit stateChanged();
}

std::unique_ptr<dynamics::Simulation> ModelSession::borrowSimulation() {
    if (sim_) atDocumentState_ = false;
    return std::move(sim_);
}

void ModelSession::returnSimulation(std::unique_ptr<dynamics::Simulation> sim) {
    sim_ = std::move(sim);
    if (sim_) refreshSnapshot();
    emit stateChanged();
}

void ModelSession::showLiveState(const dynamics::Snapshot& snapshot,
                                 const std::vector<double>& positions,
                                 const std::vector<double>& velocities) {
    snapshot_ = snapshot;
    positions_ = positions;
    velocities_ = velocities;
    emit stateChanged();
}

void ModelSession::resetSimulation() {
    if (!doc_ || atDocumentState_) return;
    emit aboutToChange();
    QString why;
    if (!rebuild(nullptr, &why)) emit logMessage(tr("error: %1").arg(why));
    emit stateChanged();
}

void ModelSession::simulationStateChanged() {
    if (!sim_) return;
    atDocumentState_ = false;
    refreshSnapshot();
    emit stateChanged();
}

void ModelSession::refreshSnapshot() {
    if (!sim_) return;
    snapshot_ = sim_->snapshot();
    positions_.resize(sim_->dofCount());
    velocities_.resize(sim_->dofCount());
    for (int i = 0; i < sim_->dofCount(); ++i) {
        positions_[i] = sim_->position(i);
        velocities_[i] = sim_->velocity(i);
    }
}

}  // namespace sinew::gui
