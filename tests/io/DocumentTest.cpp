// The Document keeps everything through load/save, saves atomically, and survives any
// input without crashing.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>

#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"
#include "sinew/model/DocumentEdits.h"

namespace fs = std::filesystem;
using sinew::io::Document;

namespace {

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

fs::path tempDir() {
    fs::path dir = fs::temp_directory_path() / ("sinew-doc-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

// Every element, attribute, comment and text, as a canonical listing, for comparing trees.
void listNodes(const tinyxml2::XMLNode* n, std::string& out, int depth = 0) {
    for (auto* c = n->FirstChild(); c; c = c->NextSibling()) {
        out += std::string(depth, ' ');
        if (auto* e = c->ToElement()) {
            out += "<" + std::string(e->Name());
            for (auto* a = e->FirstAttribute(); a; a = a->Next())
                out += " " + std::string(a->Name()) + "=" + a->Value();
            out += ">\n";
            listNodes(e, out, depth + 1);
        } else if (c->ToComment()) {
            out += "#comment " + std::string(c->Value()) + "\n";
        } else if (auto* t = c->ToText()) {
            out += "#text " + std::string(t->Value()) + "\n";
        } else {
            out += "#other " + std::string(c->Value() ? c->Value() : "") + "\n";
        }
    }
}

std::string listing(const Document& d) {
    std::string out;
    listNodes(&d.xml(), out);
    return out;
}

void expectRoundTrip(const fs::path& file) {
    Document original;
    sinew::io::LoadError err;
    ASSERT_TRUE(original.loadFile(file.string(), &err)) << err.message;
    const fs::path out = tempDir() / ("roundtrip-" + file.filename().string());
    std::string error;
    ASSERT_TRUE(original.saveFile(out.string(), &error)) << error;
    Document again;
    ASSERT_TRUE(again.loadFile(out.string(), &err)) << err.message;
    EXPECT_EQ(listing(original), listing(again)) << file;
    // A second save is byte-identical to the first: saving is stable.
    const fs::path out2 = tempDir() / ("roundtrip2-" + file.filename().string());
    ASSERT_TRUE(again.saveFile(out2.string(), &error)) << error;
    EXPECT_EQ(readFile(out), readFile(out2));
}

}  // namespace

TEST(Document, EveryShippedModelRoundTrips) {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(SINEW_MODELS))
        if (entry.path().extension() == ".nmcb") {
            expectRoundTrip(entry.path());
            ++count;
        }
    EXPECT_GE(count, 3);
}

TEST(Document, UnknownElementsAttributesAndCommentsSurvive) {
    const fs::path file = fs::path(SINEW_TEST_DATA) / "model" / "unknown_elements.nmcb";
    expectRoundTrip(file);
    Document d;
    sinew::io::LoadError err;
    ASSERT_TRUE(d.loadFile(file.string(), &err));
    const std::string text = d.toString();
    for (const char* kept : {"<Perturbations>", "GaussianPulse", "<!-- a comment Sinew must keep -->",
                             "Colour=\"teal\"", "<Contacts>", "<FancyThing", "1.6755e-007",
                             "<View>", "<RIGIDBODY"})
        EXPECT_NE(text.find(kept), std::string::npos) << kept;
    // And the model still compiles, with warnings only.
    auto compiled = sinew::model::compile(d);
    EXPECT_TRUE(compiled.ok()) << compiled.diagnostics.format();
    EXPECT_GT(compiled.diagnostics.warningCount(), 0);
}

TEST(Document, EditsKeepTheRestOfTheFile) {
    Document d;
    sinew::io::LoadError err;
    ASSERT_TRUE(d.loadFile((fs::path(SINEW_TEST_DATA) / "model" / "unknown_elements.nmcb").string(), &err));
    const std::string before = listing(d);
    ASSERT_TRUE(sinew::model::setDofState(d, "LINK1RZ", 0.5, -0.25));
    ASSERT_TRUE(sinew::model::setNeuronSynapse(d, "neuron1", 0.3));
    EXPECT_FALSE(sinew::model::setDofState(d, "nosuchdof", 0, 0));
    auto compiled = sinew::model::compile(d);
    ASSERT_TRUE(compiled.ok()) << compiled.diagnostics.format();
    EXPECT_DOUBLE_EQ(compiled.model->bodies[1].dofs[0].position, 0.5);
    EXPECT_DOUBLE_EQ(compiled.model->bodies[1].dofs[0].velocity, -0.25);
    EXPECT_DOUBLE_EQ(compiled.model->neurons[0].synapse, 0.3);
    const std::string text = d.toString();
    EXPECT_NE(text.find("0.3 0"), std::string::npos);  // the synapse's second number kept
    EXPECT_NE(text.find("GaussianPulse"), std::string::npos);
    EXPECT_EQ(before.size() > 0, true);
}

// Saves keep the file as it was written where it was not changed (issue 13: Save As
// re-indented the whole file), and what they write always reads back as the edited tree.
namespace {

std::unique_ptr<Document> loaded(const std::string& text) {
    auto d = std::make_unique<Document>();
    sinew::io::LoadError err;
    EXPECT_TRUE(d->loadString(text, "test.nmcb", &err)) << err.message;
    return d;
}

// The saved text reads back as the tree that was saved.
void expectReadsBack(const Document& d) {
    Document again;
    sinew::io::LoadError err;
    ASSERT_TRUE(again.loadString(d.toString(), "again.nmcb", &err)) << err.message << "\n"
                                                                    << d.toString();
    EXPECT_EQ(listing(again), listing(d)) << d.toString();
}

// Lines of `text` that are not in `other` (as many times as they are there).
int linesNotIn(const std::string& text, const std::string& other) {
    std::multiset<std::string> pool;
    std::istringstream b(other);
    for (std::string l; std::getline(b, l);) pool.insert(l);
    int missing = 0;
    std::istringstream a(text);
    for (std::string l; std::getline(a, l);) {
        const auto it = pool.find(l);
        if (it == pool.end()) ++missing;
        else pool.erase(it);
    }
    return missing;
}

}  // namespace

TEST(Document, AnUnchangedFileIsSavedByteForByte) {
    for (const auto& entry : fs::directory_iterator(SINEW_MODELS))
        if (entry.path().extension() == ".nmcb") {
            const std::string text = readFile(entry.path());
            EXPECT_EQ(loaded(text)->toString(), text) << entry.path();
        }
    // Tabs, CRLF, single quotes, entities, CDATA, comments, an empty element, a BOM.
    const std::string odd =
        "\xEF\xBB\xBF<?xml version='1.0'?>\r\n<!-- head -->\r\n<NeuromechanicFile>\r\n"
        "\t<Bodies  >\r\n\t\t<RigidBody Name='a' Note=\"x &amp; y\"><Mass>1</Mass><Empty/>\r\n"
        "\t\t<![CDATA[raw <text>]]></RigidBody>\r\n\t</Bodies>\r\n</NeuromechanicFile>\r\n\r\n";
    EXPECT_EQ(loaded(odd)->toString(), odd);
}

TEST(Document, AnEditChangesOnlyItsLines) {
    const std::string text = readFile(fs::path(SINEW_MODELS) / "three_link_pendulum_muscles.nmcb");
    auto doc = loaded(text);
    Document& d = *doc;
    ASSERT_TRUE(sinew::model::setDofState(d, "link2rz", 0.5, 0));
    ASSERT_TRUE(sinew::model::setNeuronSynapse(d, "NeuronLink1A", 0.25));
    const std::string saved = d.toString();
    EXPECT_EQ(linesNotIn(saved, text), 2) << saved;
    EXPECT_EQ(linesNotIn(text, saved), 2);
    expectReadsBack(d);
}

TEST(Document, AddedAndDeletedElementsAreIndentedLikeTheirSiblings) {
    const std::string text = readFile(fs::path(SINEW_MODELS) / "three_link_pendulum.nmcb");
    auto doc = loaded(text);
    Document& d = *doc;
    sinew::model::MuscleSpec m;
    m.name = "MuscleLink1A";
    m.path = {{"base", {-0.03, 0, 0}}, {"link1", {0, 0.12, 0}}};
    std::string error;
    ASSERT_TRUE(sinew::model::addMuscle(d, m, &error)) << error;
    const std::string saved = d.toString();
    EXPECT_EQ(linesNotIn(text, saved), 0) << saved;  // every line the file had is kept
    expectReadsBack(d);
    // The new muscle's lines are indented a level per depth below its section.
    const std::size_t muscles = saved.find("<Muscles>");
    ASSERT_NE(muscles, std::string::npos);
    const std::size_t line = saved.rfind('\n', muscles);
    const std::string indent = saved.substr(line + 1, muscles - line - 1);
    EXPECT_NE(saved.find("\n" + indent + "    <Muscle Name=\"MuscleLink1A\">"), std::string::npos)
        << saved;
    EXPECT_NE(saved.find("\n" + indent + "        <MotorNeuron>NeuronLink1A</MotorNeuron>"),
              std::string::npos);
    // Deleting it again gives the file back, but for the sections it created.
    auto* muscle = sinew::io::firstChild(sinew::io::firstChild(d.root(), "Muscles"), "Muscle");
    ASSERT_TRUE(sinew::model::removeElement(d, muscle, &error)) << error;
    expectReadsBack(d);
    EXPECT_EQ(linesNotIn(text, d.toString()), 0);
}

TEST(Document, EverySingleEditReadsBack) {
    // Each element's text or attribute changed in turn, or the element removed: the save
    // always reads back as the edited tree.
    const std::string text =
        readFile(fs::path(SINEW_TEST_DATA) / "model" / "unknown_elements.nmcb");
    int elements = 0;
    for (int edit = 0; edit < 3; ++edit)
        for (int k = 0;; ++k) {
            auto doc = loaded(text);
            Document& d = *doc;
            std::vector<tinyxml2::XMLElement*> all;
            std::function<void(tinyxml2::XMLElement*)> walk = [&](tinyxml2::XMLElement* e) {
                all.push_back(e);
                for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) walk(c);
            };
            walk(d.root());
            if (k >= static_cast<int>(all.size())) break;
            tinyxml2::XMLElement* e = all[k];
            if (edit == 0 && !e->FirstChildElement()) sinew::io::setText(e, "1 < 2 & \"3\"");
            if (edit == 1) e->SetAttribute("Added", "it's <new>");
            if (edit == 2 && e != d.root()) e->Parent()->DeleteChild(e);
            expectReadsBack(d);
            ++elements;
        }
    EXPECT_GT(elements, 30);
}

TEST(Document, RandomEditsReadBackAndOddTextIsKeptAsWritten) {
    const std::string text = readFile(fs::path(SINEW_MODELS) / "three_link_pendulum_muscles.nmcb");
    std::mt19937 random(13);
    // Many edits at once: texts, attributes, elements added, moved and removed.
    for (int round = 0; round < 200; ++round) {
        auto doc = loaded(text);
        for (int edit = 0; edit < 1 + round % 12; ++edit) {
            std::vector<tinyxml2::XMLElement*> all;
            std::function<void(tinyxml2::XMLElement*)> walk = [&](tinyxml2::XMLElement* e) {
                all.push_back(e);
                for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) walk(c);
            };
            walk(doc->root());
            tinyxml2::XMLElement* e = all[random() % all.size()];
            switch (random() % 5) {
                case 0: sinew::io::setText(e, std::to_string(random() % 1000) + "\n  x"); break;
                case 1:
                    e->SetAttribute(random() % 2 ? "Name" : "New", static_cast<int>(random() % 7));
                    break;
                case 2: e->InsertNewChildElement("Added")->InsertNewChildElement("Deeper"); break;
                case 3:
                    if (e != doc->root()) e->Parent()->DeleteChild(e);
                    break;
                default:
                    if (e != doc->root() && e->Parent() != doc->root())
                        e->Parent()->Parent()->InsertFirstChild(e);  // moved up a level
            }
        }
        expectReadsBack(*doc);
    }
    // Bytes changed at random in the file: whatever still loads is saved exactly as written.
    int kept = 0;
    for (int round = 0; round < 300; ++round) {
        std::string odd = text;
        for (int k = 0; k < 3; ++k)
            odd[random() % odd.size()] = " \t\n<>/=\"'a!?-[]&;"[random() % 17];
        Document d;
        sinew::io::LoadError err;
        if (!d.loadString(odd, "odd.nmcb", &err)) continue;
        EXPECT_EQ(d.toString(), odd);
        ++kept;
    }
    EXPECT_GT(kept, 50);
}

TEST(Document, FailedSaveLeavesTheOldFileIntact) {
    const fs::path target = tempDir() / "keep.nmcb";
    { std::ofstream(target) << "<NeuromechanicFile><!-- old --></NeuromechanicFile>"; }
    const std::string old = readFile(target);

    Document big;
    std::string huge = "<NeuromechanicFile><Blob>" + std::string(1 << 20, 'x') + "</Blob></NeuromechanicFile>";
    sinew::io::LoadError err;
    ASSERT_TRUE(big.loadString(huge, "big", &err));
    // Make writes fail part-way: a file-size limit smaller than the document.
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit saved{};
    getrlimit(RLIMIT_FSIZE, &saved);
    rlimit small = saved;
    small.rlim_cur = 4096;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string error;
    const bool ok = big.saveFile(target.string(), &error);
    setrlimit(RLIMIT_FSIZE, &saved);
    EXPECT_FALSE(ok);
    EXPECT_FALSE(error.empty());
    EXPECT_EQ(readFile(target), old);
    // No temporary file left behind.
    int files = 0;
    for (const auto& e : fs::directory_iterator(target.parent_path()))
        files += e.path().filename().string().rfind("keep.nmcb", 0) == 0;
    EXPECT_EQ(files, 1);
}

TEST(Document, SaveIntoAMissingFolderFailsCleanly) {
    Document d;
    sinew::io::LoadError err;
    ASSERT_TRUE(d.loadString("<NeuromechanicFile/>", "x", &err));
    std::string error;
    EXPECT_FALSE(d.saveFile("/nonexistent-folder/sub/x.nmcb", &error));
    EXPECT_NE(error.find("cannot write"), std::string::npos);
}

TEST(Document, HostileInputsGiveErrorsNotCrashes) {
    sinew::io::LoadError err;
    Document d;
    EXPECT_FALSE(d.loadString("", "empty", &err));
    EXPECT_FALSE(d.loadString(std::string("\x00\x01\x02garbage", 10), "nul", &err));
    std::mt19937 rng(42);
    std::string junk(100000, '\0');
    for (auto& c : junk) c = static_cast<char>(rng() % 256);
    EXPECT_FALSE(d.loadString(junk, "junk", &err));
    // Deep nesting is refused by depth, not by a stack overflow.
    std::string deep;
    for (int i = 0; i < 200000; ++i) deep += "<a>";
    EXPECT_FALSE(d.loadString(deep, "deep", &err));
    EXPECT_NE(err.message.find("nested deeper"), std::string::npos) << err.message;
    // A document that parses but is no body file compiles to a diagnostic.
    ASSERT_TRUE(d.loadString("<html><body/></html>", "page.html", &err));
    auto r = sinew::model::compile(d);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.diagnostics.errorCount(), 1);
}

TEST(Document, LoadModelReportsAMissingFile) {
    auto loaded = sinew::model::loadModel("/no/such/file.nmcb");
    EXPECT_FALSE(loaded.compiled.ok());
    ASSERT_EQ(loaded.compiled.diagnostics.items().size(), 1u);
    EXPECT_NE(loaded.compiled.diagnostics.items()[0].format().find("/no/such/file.nmcb: error: cannot open"),
              std::string::npos);
}

namespace {

tinyxml2::XMLElement* named(Document& d, const char* section, const char* tag, const char* name) {
    for (auto* s : sinew::io::children(d.root(), section))
        for (auto* e : sinew::io::children(s, tag))
            if (sinew::io::nameOf(e) == name) return e;
    return nullptr;
}

}  // namespace

TEST(DocumentEdits, RenamingCarriesEveryReference) {
    Document d;
    sinew::io::LoadError err;
    ASSERT_TRUE(d.loadFile(std::string(SINEW_MODELS) + "/three_link_pendulum_muscles.nmcb", &err));
    std::string why;
    ASSERT_TRUE(sinew::model::renameElement(d, named(d, "Bodies", "RigidBody", "link1"), "upperArm", &why)) << why;
    ASSERT_TRUE(sinew::model::renameElement(d, named(d, "Neurons", "Neuron", "NeuronLink2A"), "Flexor2", &why)) << why;
    ASSERT_TRUE(sinew::model::renameElement(d, named(d, "Functions", "Spline", "activeforcelengthcurve"), "afl", &why)) << why;

    const auto compiled = sinew::model::compile(d);
    ASSERT_TRUE(compiled.ok()) << compiled.diagnostics.format();
    const sinew::model::Model& m = *compiled.model;
    const int arm = m.findBody("upperArm");
    ASSERT_GE(arm, 0);
    EXPECT_EQ(m.bodies[m.findBody("link2")].parent, arm);  // FrameLocation Parent followed
    const auto& mono = m.muscles[m.findMuscle("MuscleLink1A")];
    EXPECT_EQ(mono.path.back().body, arm);  // path points followed
    EXPECT_EQ(m.neurons[m.muscles[m.findMuscle("MuscleLink2A")].neuron].name, "Flexor2");
    for (const auto& mu : m.muscles) EXPECT_EQ(m.splines[mu.activeForceLength].name, "afl");
    EXPECT_EQ(d.toString().find("\"link1\""), std::string::npos);

    // Refused, and nothing changes.
    const std::string before = d.toString();
    auto* link2 = named(d, "Bodies", "RigidBody", "link2");
    EXPECT_FALSE(sinew::model::renameElement(d, link2, "UPPERARM", &why));
    EXPECT_NE(why.find("already a RigidBody named 'upperArm'"), std::string::npos) << why;
    EXPECT_FALSE(sinew::model::renameElement(d, link2, "Ground", &why));
    EXPECT_FALSE(sinew::model::renameElement(d, link2, "fore arm", &why));
    EXPECT_NE(why.find("spaces"), std::string::npos) << why;
    EXPECT_FALSE(sinew::model::renameElement(d, link2, "", &why));
    EXPECT_FALSE(sinew::model::renameElement(d, sinew::io::firstChild(d.root(), "Bodies"), "x", &why));
    EXPECT_EQ(d.toString(), before);
}

TEST(DocumentEdits, RenamingADofOrMuscleRenamesItsRecordedColumns) {
    std::string text = readFile(fs::path(SINEW_MODELS) / "three_link_pendulum_muscles.nmcb");
    const auto end = text.rfind("</NeuromechanicFile>");
    ASSERT_NE(end, std::string::npos);
    text.insert(end, "<Dynamic><Columns>time link1rz LINK1RZ_velocity MuscleLink1A_force "
                     "MuscleLink1A_activation link2rz</Columns><Samples>0 0 0 0 0 0</Samples></Dynamic>\n");
    Document d;
    sinew::io::LoadError err;
    ASSERT_TRUE(d.loadString(text, "t.nmco", &err));
    tinyxml2::XMLElement* dof = nullptr;
    for (auto* b : sinew::io::children(sinew::io::firstChild(d.root(), "Bodies"), "RigidBody"))
        for (auto* x : sinew::io::children(b, "DegreeOfFreedom"))
            if (sinew::io::nameOf(x) == "link1rz") dof = x;
    ASSERT_TRUE(dof);
    std::string why;
    ASSERT_TRUE(sinew::model::renameElement(d, dof, "shoulder", &why)) << why;
    ASSERT_TRUE(sinew::model::renameElement(d, named(d, "Muscles", "Muscle", "MuscleLink1A"), "m1", &why)) << why;
    const auto* columns = sinew::io::firstChild(sinew::io::firstChild(d.root(), "Dynamic"), "Columns");
    EXPECT_EQ(sinew::io::textOf(columns),
              "time shoulder shoulder_velocity m1_force m1_activation link2rz");
    EXPECT_TRUE(sinew::model::compile(d).ok());
}

TEST(DocumentEdits, AttributesFromTheTreesText) {
    Document d;
    sinew::io::LoadError err;
    ASSERT_TRUE(d.loadString(R"(<NeuromechanicFile><A Name="a" Parent="ground" Type="Rotation"/></NeuromechanicFile>)",
                             "t.nmcb", &err));
    auto* a = sinew::io::firstChild(d.root(), "A");
    std::string why;
    ASSERT_TRUE(sinew::model::setAttributesFromText(a, R"( Type = "Translation"  Extra='x y' )", &why)) << why;
    EXPECT_STREQ(a->Attribute("Type"), "Translation");
    EXPECT_STREQ(a->Attribute("Extra"), "x y");
    EXPECT_EQ(a->Attribute("Parent"), nullptr);  // left out: removed
    EXPECT_STREQ(a->Attribute("Name"), "a");     // Name is not this text's business
    const std::string before = d.toString();
    for (const char* bad : {"Type=Rotation", "Type=\"Rotation", "=\"x\"", "Name=\"b\"", "T=\"1\" t=\"2\"",
                            "1st=\"x\"", "-a=\"x\""}) {
        EXPECT_FALSE(sinew::model::setAttributesFromText(a, bad, &why)) << bad;
        EXPECT_FALSE(why.empty());
    }
    EXPECT_EQ(d.toString(), before);
    // Entities, so a value may hold both quotes (and &).
    ASSERT_TRUE(sinew::model::setAttributesFromText(a, R"(Note="it's &quot;x&quot; &amp; y")", &why)) << why;
    EXPECT_STREQ(a->Attribute("Note"), R"(it's "x" & y)");
    ASSERT_TRUE(sinew::model::setAttributesFromText(a, "", &why));
    EXPECT_EQ(a->FirstAttribute()->Next(), nullptr);  // only Name left
}
