// The GUI's non-widget core, driven without any widget (a QCoreApplication only): open a
// file, apply an edit, refuse one, undo, redo, merge a slider drag into one undo step, and
// the order in which ModelSession's signals fire for each, as docs/architecture.md states it.
#include <QCoreApplication>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <cmath>
#include <functional>
#include <utility>

#include "GuiTestSupport.h"
#include "session/ModelSession.h"
#include "sinew/io/ElementPath.h"
#include "sinew/model/DocumentEdits.h"

using namespace sinew;
using namespace sinew::gui;
using namespace sinew::testing;

namespace {

// Every signal of the session, by name, in the order it fired.
class SignalLog {
public:
    explicit SignalLog(ModelSession* s) {
        auto note = [this](const char* name) { return [this, name] { names << name; }; };
        QObject::connect(s, &ModelSession::aboutToChange, s, note("aboutToChange"));
        QObject::connect(s, &ModelSession::structureChanged, s, note("structureChanged"));
        QObject::connect(s, &ModelSession::simulationRebuilt, s, note("simulationRebuilt"));
        QObject::connect(s, &ModelSession::documentChanged, s, [this](bool structural) {
            names << (structural ? "documentChanged(true)" : "documentChanged(false)");
        });
        QObject::connect(s, &ModelSession::stateChanged, s, note("stateChanged"));
        QObject::connect(s, &ModelSession::modelReplaced, s, note("modelReplaced"));
        QObject::connect(s, &ModelSession::filePathChanged, s, note("filePathChanged"));
        QObject::connect(s, &ModelSession::modifiedChanged, s, [this](bool modified) {
            names << (modified ? "modifiedChanged(true)" : "modifiedChanged(false)");
        });
        QObject::connect(s, &ModelSession::editRefused, s, note("editRefused"));
        QObject::connect(s, &ModelSession::logMessage, s, note("logMessage"));
    }
    QStringList take() { return std::exchange(names, {}); }
    QStringList names;
};

// The change of one DOF's position, as the joint editor makes it.
std::function<bool(io::Document&)> setPosition(const std::string& dof, double q) {
    return [dof, q](io::Document& doc) { return model::setDofState(doc, dof, q, 0); };
}

const tinyxml2::XMLElement* massOf(const ModelSession& s, const char* body) {
    for (const auto* b : io::children(io::firstChild(s.document()->root(), "Bodies"), "RigidBody"))
        if (io::nameOf(b) == body) return io::firstChild(b, "Mass");
    return nullptr;
}

double position(ModelSession& s, const std::string& dof) {
    const auto ref = s.model()->findDof(dof);
    return ref ? s.model()->dof(*ref).position : NAN;
}

}  // namespace

class SessionTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { isolateEnvironment(); }

    void openAFileThenAnotherThatFails() {
        ModelSession s;
        SignalLog log(&s);
        QSignalSpy replaced(&s, &ModelSession::modelReplaced);
        QSignalSpy path(&s, &ModelSession::filePathChanged);
        QVERIFY(!s.hasModel());
        QVERIFY(s.open(modelPath()));
        QCOMPARE(log.take(),
                 QStringList({"aboutToChange", "simulationRebuilt", "logMessage", "modelReplaced",
                              "filePathChanged", "modifiedChanged(false)", "stateChanged"}));
        QCOMPARE(replaced.count(), 1);
        QCOMPARE(path.takeFirst().at(0).toString(), modelPath());
        QVERIFY(s.hasModel() && s.simulation() && !s.isModified());
        QCOMPARE(int(s.model()->muscles.size()), 10);
        QCOMPARE(int(s.positions().size()), s.simulation()->dofCount());
        const quint64 generation = s.modelGeneration();

        // A file that does not load: its diagnostics in the log, and the model stays.
        QTemporaryDir dir;
        const QString broken = dir.filePath("broken.nmcb");
        QFile f(broken);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("<NeuromechanicFile><Bodies>");
        f.close();
        QString error;
        QVERIFY(!s.open(broken, {}, &error));
        QVERIFY(!error.isEmpty());
        QCOMPARE(log.take(), QStringList({"logMessage"}));
        QCOMPARE(s.filePath(), modelPath());
        QCOMPARE(s.modelGeneration(), generation);
        // Declined by mayReplace: nothing at all.
        QVERIFY(!s.open(modelPath(), [] { return false; }));
        QCOMPARE(log.take(), QStringList());

        s.close();
        QCOMPARE(log.take(),
                 QStringList({"aboutToChange", "simulationRebuilt", "modelReplaced",
                              "filePathChanged", "modifiedChanged(false)", "stateChanged"}));
        QVERIFY(!s.hasModel());
        QVERIFY(s.modelGeneration() != generation);
    }

    void editUndoRedo() {
        ModelSession s;
        QVERIFY(s.open(modelPath()));
        SignalLog log(&s);
        QSignalSpy changed(&s, &ModelSession::documentChanged);
        QSignalSpy modified(&s, &ModelSession::modifiedChanged);
        const std::string original = s.document()->toString();

        QVERIFY(s.applyEdit("Set link1rz", setPosition("link1rz", 0.25)));
        QCOMPARE(log.take(),
                 QStringList({"aboutToChange", "simulationRebuilt", "modifiedChanged(true)",
                              "documentChanged(false)", "stateChanged"}));
        QCOMPARE(changed.takeFirst().at(0).toBool(), false);
        QCOMPARE(modified.takeFirst().at(0).toBool(), true);
        QCOMPARE(position(s, "link1rz"), 0.25);
        QCOMPARE(s.simulation()->position(s.simulation()->findDof("link1rz")), 0.25);
        QCOMPARE(s.undoStack()->count(), 1);
        QCOMPARE(s.undoStack()->undoText(), QStringLiteral("Set link1rz"));
        QVERIFY(s.isModified());
        const std::string edited = s.document()->toString();

        // A second edit, already modified: no modifiedChanged.
        QVERIFY(s.applyEdit("Set link2rz", setPosition("link2rz", -0.1)));
        QCOMPARE(log.take(), QStringList({"aboutToChange", "simulationRebuilt",
                                          "documentChanged(false)", "stateChanged"}));
        QCOMPARE(s.undoStack()->count(), 2);

        s.undoStack()->undo();
        QCOMPARE(log.take(), QStringList({"aboutToChange", "simulationRebuilt",
                                          "documentChanged(false)", "stateChanged"}));
        QCOMPARE(s.document()->toString(), edited);
        s.undoStack()->undo();  // back to the file as opened: clean again
        QCOMPARE(log.take(),
                 QStringList({"aboutToChange", "simulationRebuilt", "documentChanged(false)",
                              "stateChanged", "modifiedChanged(false)"}));
        QCOMPARE(s.document()->toString(), original);
        QCOMPARE(position(s, "link1rz"), 0.0);
        QVERIFY(!s.isModified());

        s.undoStack()->redo();
        QCOMPARE(log.take(),
                 QStringList({"aboutToChange", "simulationRebuilt", "documentChanged(false)",
                              "stateChanged", "modifiedChanged(true)"}));
        QCOMPARE(s.document()->toString(), edited);
        QCOMPARE(position(s, "link1rz"), 0.25);
        QCOMPARE(s.simulation()->position(s.simulation()->findDof("link1rz")), 0.25);

        // An edit that leaves the text as it is pushes nothing.
        QVERIFY(s.applyEdit("Set link1rz", setPosition("link1rz", 0.25)));
        QCOMPARE(log.take(), QStringList({"aboutToChange"}));
        QCOMPARE(s.undoStack()->index(), 1);
        // One with nothing to change (an unknown name) neither; the caller says why.
        QString error;
        QVERIFY(!s.applyEdit("Set elbow", setPosition("elbow", 1), &error));
        QCOMPARE(error, QStringLiteral("Set elbow: nothing to change"));
        QCOMPARE(log.take(), QStringList({"aboutToChange"}));
        QCOMPARE(s.document()->toString(), edited);
    }

    void refusedEditLeavesTheDocumentAsItWas() {
        ModelSession s;
        QVERIFY(s.open(modelPath()));
        QVERIFY(s.applyEdit("Set link1rz", setPosition("link1rz", 0.25)));
        SignalLog log(&s);
        QSignalSpy refused(&s, &ModelSession::editRefused);
        const std::string before = s.document()->toString();
        const tinyxml2::XMLElement* mass = massOf(s, "link1");
        const io::ElementPath path = io::ElementPath::of(mass);
        const dynamics::Simulation* sim = s.simulation();

        QString error;
        QVERIFY(!s.applyEdit(
            "Set Mass of link1",
            [&](io::Document& doc) { return model::setElementText(doc, path, "heavy", nullptr); },
            &error));
        QCOMPARE(log.take(), QStringList({"aboutToChange", "logMessage", "editRefused"}));
        QCOMPARE(refused.count(), 1);
        QCOMPARE(refused.at(0).at(0).toString(), QStringLiteral("Set Mass of link1"));
        const QString reason = refused.at(0).at(1).toString();
        QVERIFY2(reason.contains("Mass") && reason.contains("'heavy' is not a finite number"),
                 qPrintable(reason));
        QCOMPARE(error, reason);
        // Back as it was, in place: the same element, the same Simulation, no undo step.
        QCOMPARE(s.document()->toString(), before);
        QCOMPARE(massOf(s, "link1"), mass);
        QCOMPARE(QString::fromStdString(io::textOf(mass)), QStringLiteral("0.1676"));
        QVERIFY(s.simulation() == sim);
        QCOMPARE(s.undoStack()->count(), 1);
        QVERIFY(s.isModified());

        // A refused structural edit (a body that does not compile) puts the tree back and
        // says so before the refusal, so views drop what they held.
        model::BodySpec bad;
        bad.name = "link4";
        bad.parent = "link3";
        bad.mass = -1;
        QVERIFY(!s.applyEdit("Add Body link4", [&](io::Document& doc) {
            return model::addBody(doc, bad, nullptr) != nullptr;
        }));
        QCOMPARE(log.take(), QStringList({"aboutToChange", "structureChanged", "structureChanged",
                                          "documentChanged(true)", "logMessage", "editRefused"}));
        QCOMPARE(s.document()->toString(), before);

        // refuseEdit: what a view says when it cannot make an edit at all.
        s.refuseEdit("Rename", "a name cannot be empty");
        QCOMPARE(log.take(), QStringList({"logMessage", "editRefused"}));
        QCOMPARE(refused.last().at(1).toString(), QStringLiteral("a name cannot be empty"));
    }

    void structuralEditAndItsUndo() {
        ModelSession s;
        QVERIFY(s.open(modelPath()));
        SignalLog log(&s);
        model::BodySpec body;
        body.name = "link4";
        body.parent = "link3";
        body.frameLocation = {0, 0.24, 0};
        std::string why;
        QVERIFY(s.applyEdit("Add Body link4", [&](io::Document& doc) {
            return model::addBody(doc, body, &why) != nullptr;
        }));
        QCOMPARE(log.take(),
                 QStringList({"aboutToChange", "structureChanged", "simulationRebuilt",
                              "modifiedChanged(true)", "documentChanged(true)", "stateChanged"}));
        QCOMPARE(QString::fromStdString(s.model()->bodies.back().name), QStringLiteral("link4"));
        s.undoStack()->undo();
        QCOMPARE(log.take(),
                 QStringList({"aboutToChange", "structureChanged", "simulationRebuilt",
                              "documentChanged(true)", "stateChanged", "modifiedChanged(false)"}));
        QVERIFY(s.model()->bodies.back().name != "link4");
    }

    void aPathToARemovedElementIsRefusedCleanly() {
        ModelSession s;
        QVERIFY(s.open(modelPath()));
        // The tree takes an element's path, then another edit removes the element.
        const io::ElementPath path = io::ElementPath::of(io::firstChild(
            io::firstChild(io::firstChild(s.document()->root(), "Muscles"), "Muscle"), "MaxForce"));
        QCOMPARE(QString::fromStdString(path.toString()),
                 QStringLiteral("NeuromechanicFile/Muscles/Muscle[MuscleLink1A]/MaxForce"));
        std::string why;
        QVERIFY(s.applyEdit("Delete Muscle MuscleLink1A", [&](io::Document& doc) {
            return model::removeElement(
                doc, io::ElementPath::of(path.resolve(doc)->Parent()->ToElement()), &why);
        }));
        QVERIFY(!path.resolve(*s.document()));
        SignalLog log(&s);
        const std::string before = s.document()->toString();
        const int steps = s.undoStack()->count();
        QVERIFY(!s.applyEdit("Set MaxForce of MuscleLink1A", [&](io::Document& doc) {
            return model::setElementText(doc, path, "90", &why);
        }));
        QCOMPARE(QString::fromStdString(why),
                 QStringLiteral("NeuromechanicFile/Muscles/Muscle[MuscleLink1A]/MaxForce: "
                                "no such element (it was removed or renamed)"));
        QCOMPARE(log.take(), QStringList({"aboutToChange"}));
        QCOMPARE(s.document()->toString(), before);
        QCOMPARE(s.undoStack()->count(), steps);
        // Undo brings the muscle back, and the same path finds it in the restored tree.
        s.undoStack()->undo();
        QVERIFY(path.resolve(*s.document()));
        QVERIFY(s.applyEdit("Set MaxForce of MuscleLink1A", [&](io::Document& doc) {
            return model::setElementText(doc, path, "90", &why);
        }));
        QCOMPARE(s.model()->muscles.front().params.maxForce, 90.0);
    }

    void sliderDragMergesIntoOneUndoStep() {
        ModelSession s;
        QVERIFY(s.open(modelPath()));
        const std::string original = s.document()->toString();
        SignalLog log(&s);
        for (double q : {0.05, 0.1, 0.15, 0.2})
            QVERIFY(s.applyEdit("Set link1rz", setPosition("link1rz", q), nullptr,
                                QStringLiteral("drag:link1rz:1")));
        // Each step of the drag is an edit of its own (signals, a new Simulation)...
        QCOMPARE(int(log.names.count("simulationRebuilt")), 4);
        QCOMPARE(int(log.names.count("modifiedChanged(true)")), 1);
        // ...and the drag one undo step, ending where the drag ended.
        QCOMPARE(s.undoStack()->count(), 1);
        QCOMPARE(position(s, "link1rz"), 0.2);
        const std::string dragged = s.document()->toString();
        // Another key starts another step.
        QVERIFY(s.applyEdit("Set link1rz", setPosition("link1rz", 0.3), nullptr,
                            QStringLiteral("drag:link1rz:2")));
        QVERIFY(s.applyEdit("Set link2rz", setPosition("link2rz", 0.1)));  // no key: no merge
        QVERIFY(s.applyEdit("Set link2rz", setPosition("link2rz", 0.2)));
        QCOMPARE(s.undoStack()->count(), 4);
        for (int i = 0; i < 3; ++i) s.undoStack()->undo();
        QCOMPARE(s.document()->toString(), dragged);
        s.undoStack()->undo();  // the whole first drag at once
        QCOMPARE(s.document()->toString(), original);
        QCOMPARE(position(s, "link1rz"), 0.0);
        QVERIFY(!s.isModified());
        s.undoStack()->redo();
        QCOMPARE(position(s, "link1rz"), 0.2);
    }

    void resetAndBorrowedSimulation() {
        ModelSession s;
        QVERIFY(s.open(modelPath()));
        SignalLog log(&s);
        s.resetSimulation();  // already at the Document's state
        QCOMPARE(log.take(), QStringList());
        // A run borrows the Simulation and reports states; giving it back shows its state.
        std::unique_ptr<dynamics::Simulation> sim = s.borrowSimulation();
        QVERIFY(sim && !s.simulation() && s.simulationBorrowed());
        QVERIFY(!s.atDocumentState());
        sim->setPosition(sim->findDof("link1rz"), 0.4);
        s.returnSimulation(std::move(sim));
        QCOMPARE(log.take(), QStringList({"stateChanged"}));
        QCOMPARE(s.positions()[s.simulation()->findDof("link1rz")], 0.4);
        s.resetSimulation();
        QCOMPARE(log.take(), QStringList({"aboutToChange", "simulationRebuilt", "stateChanged"}));
        QVERIFY(s.atDocumentState());
        QCOMPARE(s.positions()[s.simulation()->findDof("link1rz")], 0.0);
        QVERIFY(!s.isModified());  // the Document never changed
    }
};

QTEST_GUILESS_MAIN(SessionTest)
#include "SessionTest.moc"
