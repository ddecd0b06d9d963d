#include "SnapshotCommand.h"

#include "ModelSession.h"

namespace sinew::gui {

SnapshotCommand::SnapshotCommand(ModelSession* session, const QString& label,
                                 std::shared_ptr<const io::Document> before,
                                 std::shared_ptr<const io::Document> after, QString mergeKey)
    : QUndoCommand(label),
      session_(session),
      before_(std::move(before)),
      after_(std::move(after)),
      mergeKey_(std::move(mergeKey)) {}

void SnapshotCommand::undo() { session_->restoreSnapshot(before_); }

void SnapshotCommand::redo() {
    if (applied_) {
        applied_ = false;
        return;
    }
    session_->restoreSnapshot(after_);
}

int SnapshotCommand::id() const { return mergeKey_.isEmpty() ? -1 : 0x5157; }

bool SnapshotCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = dynamic_cast<const SnapshotCommand*>(other);
    if (!o || o->mergeKey_ != mergeKey_) return false;
    after_ = o->after_;
    return true;
}

}  // namespace sinew::gui
