// The model tree: the Document's elements, values edited in place (text, drop-downs, check
// boxes), refused when the Document would not compile, undoable, searchable, and selection
// shared with the 3-D view.
#include <QAction>
#include <QComboBox>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QTextCursor>
#include <QTextDocument>
#include <QSignalSpy>
#include <QSortFilterProxyModel>
#include <QTest>
#include <QTreeView>

#include <QHeaderView>
#include <QLabel>
#include <cmath>

#include "GuiTestSupport.h"
#include "InspectorDock.h"
#include "session/SimulationController.h"
#include "LogDock.h"
#include "MainWindow.h"
#include "session/ModelSession.h"
#include "ModelTreeDock.h"
#include "ModelTreeModel.h"
#include "FrameRenderer.h"
#include "ViewportWidget.h"

using namespace sinew::gui;
using namespace sinew::testing;

namespace {

QString text(const QModelIndex& i, int column = 0, int role = Qt::DisplayRole) {
    return i.sibling(i.row(), column).data(role).toString();
}

int countChildren(const QAbstractItemModel* m, const QModelIndex& parent, const QString& tag) {
    int n = 0;
    for (int r = 0; r < m->rowCount(parent); ++r)
        if (m->index(r, 0, parent).data(ModelTreeModel::TagRole).toString().compare(tag, Qt::CaseInsensitive) == 0)
            ++n;
    return n;
}

QString plain(QString s) { return s.remove('&'); }

}  // namespace

class ModelTreeTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void opensTenMuscleModel() {
        TestWindow w = openWindow();
        ModelTreeModel* m = w->modelTree()->treeModel();
        QCOMPARE(m->rowCount(), 1);
        const QModelIndex root = m->index(0, 0);
        QCOMPARE(text(root), QStringLiteral("NeuromechanicFile"));
        QStringList sections;
        for (int r = 0; r < m->rowCount(root); ++r) sections << text(m->index(r, 0, root));
        for (const char* s : {"Functions", "Parameters", "Bodies", "Muscles", "Neurons"})
            QVERIFY2(sections.contains(QString::fromLatin1(s)), qPrintable(sections.join(',')));
        QCOMPARE(countChildren(m, m->indexForPath("NeuromechanicFile/Bodies"), "RigidBody"), 4);
        QCOMPARE(countChildren(m, m->indexForPath("NeuromechanicFile/Muscles"), "Muscle"), 10);
        QCOMPARE(countChildren(m, m->indexForPath("NeuromechanicFile/Neurons"), "Neuron"), 10);
        // Named elements show their names; values sit in the second column.
        const QModelIndex link1 = m->indexForObject("link1");
        QCOMPARE(text(link1), QStringLiteral("RigidBody [link1]"));
        const QModelIndex type = m->indexForPath("NeuromechanicFile/Parameters/EquilibrationType");
        QVERIFY(type.isValid());
        QCOMPARE(text(type, ModelTreeModel::ValueColumn), QStringLiteral("MinimumActivation"));
        // The view shows the same thing the model holds.
        QCOMPARE(w->modelTree()->view()->model()->rowCount(), 1);
    }

    void editEquilibrationTypeThenUndo() {
        TestWindow w = openWindow();
        ModelTreeDock* dock = w->modelTree();
        ModelTreeModel* m = dock->treeModel();
        QVERIFY(dock->selectPath("NeuromechanicFile/Parameters/EquilibrationType"));
        const QModelIndex source = m->indexForPath("NeuromechanicFile/Parameters/EquilibrationType");
        const QModelIndex value = dock->proxyModel()->mapFromSource(source.sibling(source.row(), ModelTreeModel::ValueColumn));
        QVERIFY(value.flags() & Qt::ItemIsEditable);
        // A real edit: the delegate's drop-down, a choice, committed.
        dock->view()->setCurrentIndex(value);
        dock->view()->edit(value);
        auto* combo = dock->view()->findChild<QComboBox*>();
        QVERIFY(combo);
        QCOMPARE(combo->count(), 3);
        QCOMPARE(combo->currentText(), QStringLiteral("MinimumActivation"));
        const int i = combo->findText("MinimumForce");
        QVERIFY(i >= 0);
        combo->setCurrentIndex(i);
        emit combo->activated(i);
        QTRY_COMPARE(text(source, ModelTreeModel::ValueColumn), QStringLiteral("MinimumForce"));
        QCOMPARE(w->session()->model()->parameters.equilibrationType, sinew::model::EquilibrationType::MinimumForce);
        QVERIFY(w->session()->isModified());
        QAction* undo = w->action("Undo");
        QCOMPARE(plain(undo->text()), QStringLiteral("Undo Set EquilibrationType"));
        undo->trigger();
        QCOMPARE(text(source, ModelTreeModel::ValueColumn), QStringLiteral("MinimumActivation"));
        QCOMPARE(w->session()->model()->parameters.equilibrationType, sinew::model::EquilibrationType::MinimumActivation);
        QVERIFY(!w->session()->isModified());
        QCOMPARE(plain(w->action("Redo")->text()), QStringLiteral("Redo Set EquilibrationType"));
        // Ctrl+Shift+Z redoes.
        QVERIFY(QTest::qWaitForWindowActive(w.window.get()));
        QTest::keyClick(w.window.get(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(text(source, ModelTreeModel::ValueColumn), QStringLiteral("MinimumForce"));
    }

    void renameCarriesReferencesAndUndoes() {
        TestWindow w = openWindow();
        ModelTreeDock* dock = w->modelTree();
        ModelTreeModel* m = dock->treeModel();
        const QModelIndex link1 = m->indexForObject("link1");
        QVERIFY(link1.flags() & Qt::ItemIsEditable);
        QCOMPARE(link1.data(Qt::EditRole).toString(), QStringLiteral("link1"));
        // As a user does it: F2 on the row, type, Return.
        QTreeView* view = dock->view();
        const QModelIndex shown = dock->proxyModel()->mapFromSource(link1);
        view->scrollTo(shown);
        view->setCurrentIndex(shown);
        view->setFocus();
        QTest::keyClick(view, Qt::Key_F2);
        auto* editor = view->findChild<QLineEdit*>();
        QVERIFY(editor);
        editor->selectAll();
        QTest::keyClicks(editor, "upperArm");
        QTest::keyClick(editor, Qt::Key_Return);
        QTRY_COMPARE(text(m->indexForObject("upperArm")), QStringLiteral("RigidBody [upperArm]"));
        const sinew::model::Model* model = w->session()->model();
        const int arm = model->findBody("upperArm");
        QVERIFY(arm >= 0);
        QCOMPARE(model->bodies[model->findBody("link2")].parent, arm);  // references followed
        QCOMPARE(model->muscles[model->findMuscle("MuscleLink1A")].path.back().body, arm);
        QCOMPARE(plain(w->action("Undo")->text()), QStringLiteral("Undo Rename RigidBody link1 to upperArm"));
        // A name that is taken is refused, with the reason, and nothing changes.
        QSignalSpy refused(w->session(), &ModelSession::editRefused);
        QVERIFY(!m->setData(m->indexForObject("link2"), QStringLiteral("UPPERARM"), Qt::EditRole));
        QCOMPARE(refused.count(), 1);
        QVERIFY(refused.front().at(1).toString().contains(QStringLiteral("already a RigidBody named 'upperArm'")));
        QVERIFY(m->indexForObject("link2").isValid());
        w->action("Undo")->trigger();
        QVERIFY(m->indexForObject("link1").isValid());
        QCOMPARE(w->session()->model()->bodies[w->session()->model()->findBody("link2")].parent,
                 w->session()->model()->findBody("link1"));
        QVERIFY(!w->session()->isModified());
    }

    void doubleClickExpandsInsteadOfRenaming() {
        TestWindow w = openWindow();
        ModelTreeDock* dock = w->modelTree();
        QTreeView* view = dock->view();
        const QModelIndex shown = dock->proxyModel()->mapFromSource(dock->treeModel()->indexForObject("link2"));
        view->scrollTo(shown);
        QVERIFY(!view->isExpanded(shown));
        QSignalSpy doubleClicked(view, &QTreeView::doubleClicked);
        // A double click is a press and release, then the double-click press and a release.
        const QPoint at = view->visualRect(shown).center();
        QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, at);
        QTest::mouseDClick(view->viewport(), Qt::LeftButton, {}, at);
        QCOMPARE(doubleClicked.count(), 1);
        QVERIFY(view->isExpanded(shown));
        QVERIFY(!view->findChild<QLineEdit*>() || !view->findChild<QLineEdit*>()->isVisible());
        QCOMPARE(w->session()->undoStack()->count(), 0);
    }

    void attributesEditReparentsAndRefusesACycle() {
        TestWindow w = openWindow();
        ModelTreeModel* m = w->modelTree()->treeModel();
        const QModelIndex frame = m->indexForPath("NeuromechanicFile/Bodies/RigidBody[link3]/FrameLocation");
        QVERIFY(frame.isValid());
        const QModelIndex attrs = frame.sibling(frame.row(), ModelTreeModel::AttributesColumn);
        QCOMPARE(attrs.data(Qt::EditRole).toString(), QStringLiteral("Parent=\"link2\""));
        QVERIFY(attrs.flags() & Qt::ItemIsEditable);
        QVERIFY(m->setData(attrs, QStringLiteral("Parent=\"link1\""), Qt::EditRole));
        const sinew::model::Model* model = w->session()->model();
        QCOMPARE(model->bodies[model->findBody("link3")].parent, model->findBody("link1"));
        QCOMPARE(plain(w->action("Undo")->text()), QStringLiteral("Undo Set attributes of FrameLocation"));
        // link1 under link3 (which now hangs from link1): a cycle, refused by the compiler.
        QSignalSpy refused(w->session(), &ModelSession::editRefused);
        const QModelIndex frame1 = m->indexForPath("NeuromechanicFile/Bodies/RigidBody[link1]/FrameLocation");
        QVERIFY(!m->setData(frame1.sibling(frame1.row(), ModelTreeModel::AttributesColumn),
                            QStringLiteral("Parent=\"link3\""), Qt::EditRole));
        QCOMPARE(refused.count(), 1);
        QVERIFY2(refused.front().at(1).toString().contains(QStringLiteral("cycle")),
                 qPrintable(refused.front().at(1).toString()));
        // A value holding a double quote is shown in single quotes, so it edits back.
        QVERIFY(m->setData(attrs, QStringLiteral("Parent=\"link1\" Note='say \"hi\"'"), Qt::EditRole));
        QCOMPARE(attrs.data(Qt::EditRole).toString(), QStringLiteral("Parent=\"link1\" Note='say \"hi\"'"));
        QVERIFY(m->setData(attrs, attrs.data(Qt::EditRole).toString() + QStringLiteral(" "), Qt::EditRole));
        QCOMPARE(QString::fromUtf8(m->element(frame)->Attribute("Note")), QStringLiteral("say \"hi\""));
        // Both quotes (and &): entities, and the text still edits back unchanged.
        QVERIFY(m->setData(attrs, QStringLiteral("Parent=\"link1\" Note=\"it's &quot;x&quot; &amp; y\""), Qt::EditRole));
        QCOMPARE(attrs.data(Qt::EditRole).toString(), QStringLiteral("Parent=\"link1\" Note=\"it's &quot;x&quot; &amp; y\""));
        QVERIFY(m->setData(attrs, attrs.data(Qt::EditRole).toString() + QStringLiteral(" "), Qt::EditRole));
        QCOMPARE(QString::fromUtf8(m->element(frame)->Attribute("Note")), QStringLiteral("it's \"x\" & y"));
        // Text that is not name="value" pairs is refused before it reaches the Document.
        QVERIFY(!m->setData(attrs, QStringLiteral("Parent=link2"), Qt::EditRole));
        QCOMPARE(refused.count(), 2);
        QCOMPARE(w->session()->model()->bodies[w->session()->model()->findBody("link3")].parent,
                 w->session()->model()->findBody("link1"));
    }

    void invalidValueIsRefused() {
        TestWindow w = openWindow();
        ModelTreeModel* m = w->modelTree()->treeModel();
        const QModelIndex mass = m->indexForPath("NeuromechanicFile/Bodies/RigidBody[link1]/Mass");
        QVERIFY(mass.isValid());
        const QModelIndex value = mass.sibling(mass.row(), ModelTreeModel::ValueColumn);
        const QString old = value.data().toString();
        const int line = m->element(mass)->GetLineNum();
        QVERIFY(line > 0);
        QSignalSpy refused(w->session(), &ModelSession::editRefused);
        // Through the view's editor, as a user types it.
        auto* proxy = w->modelTree()->proxyModel();
        const QModelIndex shown = proxy->mapFromSource(value);
        w->modelTree()->view()->scrollTo(shown);
        w->modelTree()->view()->edit(shown);
        auto* editor = w->modelTree()->view()->findChild<QLineEdit*>();
        QVERIFY(editor);
        editor->selectAll();
        QTest::keyClicks(editor, "-2");
        QTest::keyClick(editor, Qt::Key_Return);
        QTRY_COMPARE(refused.count(), 1);
        QCOMPARE(value.data().toString(), old);  // the old value is kept
        QVERIFY(!w->session()->isModified());
        QVERIFY(!w->session()->undoStack()->canUndo());
        // The reason, with where it is: file:line: error: path: message.
        const QString reason = refused.first().at(1).toString();
        QVERIFY2(reason.contains(QStringLiteral("three_link_pendulum_muscles.nmcb:%1: error:").arg(line)), qPrintable(reason));
        QVERIFY2(reason.contains("Mass must be > 0"), qPrintable(reason));
        QCOMPARE(w.prompts->errors.size(), 1);
        QVERIFY(w.prompts->errors.first().contains("Mass must be > 0"));
        QVERIFY(w->log()->text().contains(reason));
        // Double-clicking the diagnostic in the log selects the element it names.
        w->modelTree()->selectPath("NeuromechanicFile/Parameters");
        QPlainTextEdit* log = w->log()->editor();
        const QTextCursor at = log->document()->find(QStringLiteral("RigidBody[link1]/Mass: Mass must be"));
        QVERIFY(!at.isNull());
        log->setTextCursor(at);
        log->ensureCursorVisible();
        QTest::mouseDClick(log->viewport(), Qt::LeftButton, {}, log->cursorRect(at).center());
        const QModelIndex selected = w->modelTree()->proxyModel()->mapToSource(w->modelTree()->view()->currentIndex());
        QCOMPARE(selected.data(ModelTreeModel::PathRole).toString(),
                 QStringLiteral("NeuromechanicFile/Bodies/RigidBody[link1]/Mass"));
        // Not a number either.
        QVERIFY(!m->setData(value, "two"));
        QCOMPARE(value.data().toString(), old);
        QVERIFY(refused.last().at(1).toString().contains("not a finite number"));
        // A good value goes in, and the line numbers still point into the file.
        QVERIFY(m->setData(value, "1.5"));
        QCOMPARE(w->session()->model()->bodies[w->session()->model()->findBody("link1")].mass, 1.5);
        QCOMPARE(m->element(mass)->GetLineNum(), line);
    }

    void booleanIsCheckBox() {
        TestWindow w = openWindow();
        ModelTreeModel* m = w->modelTree()->treeModel();
        const QModelIndex locked =
            m->indexForPath("NeuromechanicFile/Bodies/RigidBody[link2]/DegreeOfFreedom[link2rz]/Locked");
        QVERIFY(locked.isValid());
        const QModelIndex value = locked.sibling(locked.row(), ModelTreeModel::ValueColumn);
        QVERIFY(value.flags() & Qt::ItemIsUserCheckable);
        QCOMPARE(value.data(Qt::CheckStateRole).toInt(), int(Qt::Unchecked));
        QVERIFY(m->setData(value, Qt::Checked, Qt::CheckStateRole));
        QCOMPARE(value.data(Qt::CheckStateRole).toInt(), int(Qt::Checked));
        const auto* model = w->session()->model();
        QVERIFY(model->dof(*model->findDof("link2rz")).locked);
        QCOMPARE(plain(w->action("Undo")->text()), QStringLiteral("Undo Set Locked of link2rz"));
        w->action("Undo")->trigger();
        QCOMPARE(value.data(Qt::CheckStateRole).toInt(), int(Qt::Unchecked));
    }

    void searchFilters() {
        TestWindow w = openWindow();
        ModelTreeDock* dock = w->modelTree();
        QTest::keyClicks(dock->searchBox(), "MuscleLink12");
        QSortFilterProxyModel* p = dock->proxyModel();
        const QModelIndex root = p->index(0, 0);
        QStringList sections;
        for (int r = 0; r < p->rowCount(root); ++r) sections << text(p->index(r, 0, root));
        QVERIFY2(sections.contains("Muscles") && !sections.contains("Bodies") && !sections.contains("Functions"),
                 qPrintable(sections.join(',')));
        QModelIndex muscles;
        for (int r = 0; r < p->rowCount(root); ++r)
            if (text(p->index(r, 0, root)) == "Muscles") muscles = p->index(r, 0, root);
        QCOMPARE(p->rowCount(muscles), 2);  // MuscleLink12A and MuscleLink12B
        QVERIFY(dock->view()->isExpanded(muscles));
        dock->searchBox()->clear();
        QVERIFY(p->rowCount(root) >= 6);
    }

    void selectionHighlightsAndPickSelects() {
        TestWindow w = openWindow();
        ViewportWidget* v = w->viewport();
        QVERIFY(waitSettled(v));
        // Tree -> view.
        QVERIFY(w->modelTree()->selectPath("NeuromechanicFile/Muscles/Muscle[MuscleLink12B]/MaxForce"));
        QCOMPARE(v->highlight(), QStringLiteral("MuscleLink12B"));
        const int object = v->scene().findObject("MuscleLink12B");
        QVERIFY(object >= 0);
        bool highlighted = false;
        for (const auto& prim : v->scene().primitives) highlighted = highlighted || (prim.object == object && prim.highlighted);
        QVERIFY(highlighted);
        // View -> tree: click a pixel of link2.
        QVERIFY(waitSettled(v));
        const QSize s = v->frameSize();
        const std::vector<int> ids = v->renderer()->objectIds(v->scene(), v->camera(), s.width(), s.height());
        const int link2 = v->scene().findObject("link2");
        QVERIFY(link2 >= 0);
        QPoint hit(-1, -1);
        for (int i = 0; i < static_cast<int>(ids.size()) && hit.x() < 0; ++i)
            if (ids[i] == link2) {
                // Prefer a pixel with link2 all around it (not an edge).
                const int x = i % s.width(), y = i / s.width();
                if (x > 2 && y > 2 && x < s.width() - 3 && y < s.height() - 3 && ids[i - 2] == link2 &&
                    ids[i + 2] == link2 && ids[i - 2 * s.width()] == link2 && ids[i + 2 * s.width()] == link2)
                    hit = QPoint(x, y);
            }
        QVERIFY(hit.x() >= 0);
        QTest::mouseClick(v, Qt::LeftButton, {}, hit);
        QCOMPARE(v->highlight(), QStringLiteral("link2"));
        const QModelIndex current = w->modelTree()->proxyModel()->mapToSource(w->modelTree()->view()->currentIndex());
        QCOMPARE(current.data(ModelTreeModel::PathRole).toString(), QStringLiteral("NeuromechanicFile/Bodies/RigidBody[link2]"));
        // Clicking the background clears both.
        QTest::mouseClick(v, Qt::LeftButton, {}, QPoint(2, 2));
        QCOMPARE(v->highlight(), QString());
    }

    void namesAreReadableAndTheInspectorIsLive() {
        TestWindow w = openWindow();
        QTreeView* view = w->modelTree()->view();
        QCOMPARE(view->header()->sectionResizeMode(ModelTreeModel::ElementColumn),
                 QHeaderView::Interactive);
        // Picking a muscle in the view (as the view does) selects and reveals its row, whose
        // label fits its column.
        w->modelTree()->selectObject(QStringLiteral("MuscleLink12B"));
        const QAbstractItemView* items = view;
        QTRY_VERIFY(items->sizeHintForColumn(ModelTreeModel::ElementColumn) <=
                    view->columnWidth(ModelTreeModel::ElementColumn));
        const QModelIndex row = view->currentIndex();
        QCOMPARE(row.data().toString(), QStringLiteral("Muscle [MuscleLink12B]"));
        QFont bold = view->font();
        bold.setBold(true);
        const int needed = view->visualRect(row).left() +
                           QFontMetrics(bold).horizontalAdvance(row.data().toString());
        QVERIFY2(needed <= view->columnWidth(ModelTreeModel::ElementColumn),
                 qPrintable(QStringLiteral("%1 > %2").arg(needed).arg(view->columnWidth(0))));

        // The inspector names it and shows its values at the state shown.
        InspectorDock* inspector = w->inspector();
        QVERIFY(inspector->isVisible());
        QCOMPARE(inspector->object(), QStringLiteral("MuscleLink12B"));
        QVERIFY(inspector->title()->text().contains(QStringLiteral("MuscleLink12B")));
        QVERIFY(inspector->title()->text().contains(QStringLiteral("NeuronLink12B")));
        const int m = w->session()->model()->findMuscle("MuscleLink12B");
        auto state = [&] { return w->session()->simulation()->muscleState(m); };
        QCOMPARE(inspector->value(QStringLiteral("Force (N)")),
                 QString::number(state().force, 'g', 4));
        QCOMPARE(inspector->value(QStringLiteral("L_F/L_F0")),
                 QString::number(state().normalizedFiberLength, 'g', 4));
        QCOMPARE(inspector->value(QStringLiteral("Moment arm about link2rz")),
                 QString::number(state().momentArms[1], 'g', 4));
        QCOMPARE(inspector->value(QStringLiteral("Moment arm about link3rz")),
                 QString::number(0.0, 'g', 4));
        // Live during a run: the values follow the state shown.
        for (const char* set : {"link1rz=20deg", "link2rz=20deg", "link3rz=20deg"})
            QVERIFY(w->applyDofSetting(set));
        const QString still = inspector->value(QStringLiteral("Length L_M (m)"));
        QCOMPARE(still, QString::number(state().length, 'g', 5));
        QStringList seen;
        connect(w->session(), &ModelSession::stateChanged, this, [&] {
            if (w->simulation()->isRunning())
                seen << inspector->value(QStringLiteral("Length L_M (m)"));
        });
        w->action("Run")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(seen.size() >= 3 && seen.last() != still, 20000);
        w->action("Pause")->trigger();
        QCOMPARE(inspector->value(QStringLiteral("Length L_M (m)")),
                 QString::number(state().length, 'g', 5));
        QCOMPARE(inspector->value(QStringLiteral("Force (N)")),
                 QString::number(state().force, 'g', 4));

        // A body: its DOFs in degrees.
        w->modelTree()->selectObject(QStringLiteral("link2"));
        QCOMPARE(inspector->object(), QStringLiteral("link2"));
        const int dof = w->session()->simulation()->findDof("link2rz");
        QCOMPARE(inspector->value(QStringLiteral("link2rz position")),
                 QStringLiteral("%1 °").arg(
                     QString::number(w->session()->positions()[dof] * 180 / M_PI, 'g', 4)));
        w->modelTree()->selectObject({});
        QCOMPARE(inspector->object(), QString());
    }
};

QTEST_MAIN(ModelTreeTest)
#include "ModelTreeTest.moc"
