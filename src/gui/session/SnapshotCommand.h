#pragma once
// One model edit on the undo stack: the whole Document before and after it. Snapshot-based
// undo is simple and always right; a body file is a few tens of kilobytes.
#include <QString>
#include <QUndoCommand>
#include <memory>

#include "sinew/io/Document.h"

namespace sinew::gui {

class ModelSession;

class SnapshotCommand : public QUndoCommand {
public:
    // `mergeKey` non-empty: consecutive edits with the same key (a slider being dragged)
    // become one undo step.
    SnapshotCommand(ModelSession* session, const QString& label,
                    std::shared_ptr<const io::Document> before,
                    std::shared_ptr<const io::Document> after, QString mergeKey = {});

    void undo() override;
    void redo() override;
    int id() const override;
    bool mergeWith(const QUndoCommand* other) override;
    // "" when the step merges with nothing.
    const QString& mergeKey() const { return mergeKey_; }

private:
    ModelSession* session_;
    std::shared_ptr<const io::Document> before_, after_;
    QString mergeKey_;
    bool applied_ = true;  // pushed after the edit was made: the first redo has nothing to do
};

}  // namespace sinew::gui
