// The vocabulary (sinew/model/Vocabulary.h) is the one source of truth of the body file:
// docs/body-file.md must describe every element of it with its range and choices, and
// the compiler must enforce every range it states.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"
#include "sinew/model/Vocabulary.h"

using namespace sinew::model;

namespace {

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Section {
    int level = 0;
    std::string title, text;  // text: up to the next heading of the same or a higher level
};

std::vector<Section> sections(const std::string& doc) {
    std::vector<Section> out;
    std::istringstream in(doc);
    std::string line;
    while (std::getline(in, line)) {
        const size_t hashes = line.find_first_not_of('#');
        if (!line.empty() && line[0] == '#' && hashes != std::string::npos && line[hashes] == ' ') {
            for (auto& s : out)
                if (s.level >= static_cast<int>(hashes)) s.level = -s.level;  // closed
            out.push_back({static_cast<int>(hashes), line.substr(hashes + 1), ""});
            continue;
        }
        for (auto& s : out)
            if (s.level > 0) s.text += line + "\n";
    }
    return out;
}

// The section about <parent>'s children: its heading names `parent` alone or as the last
// part of a path (`Bodies/RigidBody Name="..."`).
const Section* sectionOf(const std::vector<Section>& all, std::string_view parent) {
    for (const auto& s : all)
        for (const char* lead : {"`", "/"})
            for (const char* tail : {"`", " "})
                if (s.title.find(std::string(lead) + std::string(parent) + tail) !=
                    std::string::npos)
                    return &s;
    return nullptr;
}

// A heading documenting <tag> in <parent> itself: `Muscles/Muscle Name="..."`.
bool hasHeading(const std::vector<Section>& all, std::string_view parent, std::string_view tag) {
    for (const auto& s : all)
        if (s.title.find(std::string(parent) + "/" + std::string(tag)) != std::string::npos)
            return true;
    return false;
}

// The table row of `tag` in a section: the line starting "| `tag" (or listing it first
// among several tags in the row's first cell). An element with one entry per Type
// attribute has one row per type: "| `Synapse Type="treevalue" ...`".
std::string rowOf(const std::string& section, std::string_view tag, std::string_view type = {}) {
    std::istringstream in(section);
    std::string line;
    const std::string key =
        "`" + std::string(tag) + (type.empty() ? "" : " Type=\"" + std::string(type) + "\"");
    while (std::getline(in, line)) {
        if (line.rfind("|", 0) != 0) continue;
        const std::string first = line.substr(0, line.find('|', 1));
        const size_t at = first.find(key);
        if (at != std::string::npos &&
            (at + key.size() >= first.size() || first[at + key.size()] == '`' ||
             first[at + key.size()] == ' '))
            return line;
    }
    return {};
}

std::string compileErrors(const std::string& xml) {
    sinew::io::Document doc;
    sinew::io::LoadError err;
    EXPECT_TRUE(doc.loadString(xml, "test.nmcb", &err)) << err.message;
    return compile(doc).diagnostics.format();
}

const char* kBody = R"(<NeuromechanicFile>
<Parameters>PARAMETERS</Parameters>
<Bodies>
<RigidBody Name="link1">
<FrameLocation Parent="ground">0 0 0</FrameLocation>
<DegreeOfFreedom Name="q" Type="Rotation"><Axis>AXIS</Axis><State>0 0</State></DegreeOfFreedom>
<Mass>MASS</Mass>
<CenterOfMass>COM</CenterOfMass>
<Inertia>0.1 0.01 0.1 0 0 0</Inertia>
</RigidBody>
</Bodies>
</NeuromechanicFile>
)";

std::string body(std::string mass = "1", std::string com = "0 0.1 0", std::string axis = "0 0 1",
                 std::string parameters = "") {
    std::string s = kBody;
    auto put = [&](const std::string& key, const std::string& value) {
        s.replace(s.find(key), key.size(), value);
    };
    put("PARAMETERS", parameters);
    put("AXIS", axis);
    put("MASS", mass);
    put("COM", com);
    return s;
}

}  // namespace

TEST(Vocabulary, EveryElementIsDocumentedWithItsRangeAndChoices) {
    const std::string doc = readFile(SINEW_DOCS "/body-file.md");
    ASSERT_FALSE(doc.empty());
    const auto all = sections(doc);
    const Section* top = nullptr;
    for (const auto& s : all)
        if (s.title == "Top level") top = &s;
    ASSERT_NE(top, nullptr) << "docs/body-file.md has no 'Top level' section";
    for (const ElementSpec& s : vocabulary()) {
        if (s.parent.empty()) continue;  // the root
        if (hasHeading(all, s.parent, s.tag)) continue;
        const Section* where = s.parent == "NeuromechanicFile" ? top : sectionOf(all, s.parent);
        ASSERT_NE(where, nullptr) << "docs/body-file.md has no heading for <" << s.parent << ">";
        const std::string row = rowOf(where->text, s.tag, s.type);
        ASSERT_FALSE(row.empty()) << "docs/body-file.md: no row for <" << s.tag
                                  << (s.type.empty() ? "" : " Type=\"" + std::string(s.type) + "\"")
                                  << "> under <" << s.parent << "> (in the section '"
                                  << where->title << "')";
        for (const auto& f : s.fields)
            EXPECT_NE(row.find(f.range.describe()), std::string::npos)
                << "the row of <" << s.tag << "> should state the range of its " << f.name << ", '"
                << f.range.describe() << "':\n"
                << row;
        if (s.content == Content::Numbers && (s.range.min > -1e300 || s.range.max < 1e300)) {
            EXPECT_NE(row.find(s.range.describe()), std::string::npos)
                << "the row of <" << s.tag << "> should state its range '" << s.range.describe()
                << "':\n"
                << row;
        }
        for (const auto c : s.choices)
            EXPECT_NE(row.find(std::string(c)), std::string::npos)
                << "the row of <" << s.tag << "> should name the choice " << c;
        if (s.required()) {
            EXPECT_NE(row.find("**required**"), std::string::npos) << row;
        }
    }
}

TEST(Vocabulary, LookupsIgnoreCaseAndListChildrenInOrder) {
    ASSERT_NE(findElement("rigidbody", "MASS"), nullptr);
    EXPECT_EQ(findElement("RigidBody", "Mass")->unit, "kg");
    EXPECT_EQ(findElement("Muscle", "Mass"), nullptr);
    const auto kids = childrenOf("DegreeOfFreedom");
    ASSERT_EQ(kids.size(), 4u);
    EXPECT_EQ(kids[0]->tag, "Axis");
    EXPECT_EQ(matchChoice(element("Parameters", "Integrator"), "cpodes").value(), "CPodes");
    EXPECT_FALSE(matchChoice(element("Parameters", "Integrator"), "CPode").has_value());
    EXPECT_EQ(listChoices({"a", "b", "c"}), "a, b or c");
}

TEST(Vocabulary, RangesDescribeThemselves) {
    EXPECT_EQ(element("RigidBody", "Mass").range.describe(), "> 0 and <= 1e9");
    EXPECT_EQ(element("RigidBody", "CenterOfMass").range.describe(), "between -1e4 and 1e4");
    EXPECT_EQ(element("Model", "PennationAngle").range.describe(), ">= 0 and < pi/2");
    EXPECT_TRUE(element("RigidBody", "Mass").range.contains(1e-12));
    EXPECT_FALSE(element("RigidBody", "Mass").range.contains(0));
    EXPECT_FALSE(element("RigidBody", "Mass").range.contains(std::nan("")));
}

TEST(Vocabulary, NamesOfEnumerationsComeFromTheTable) {
    EXPECT_EQ(integratorNames().front(), "Automatic");  // the default
    EXPECT_EQ(integratorNames().size(), element("Parameters", "Integrator").choices.size());
    EXPECT_STREQ(toString(EquilibrationType::UserDefined), "UserDefined");
    EXPECT_EQ(parseEquilibrationType("minimumFORCE"), EquilibrationType::MinimumForce);
    EXPECT_EQ(equilibrationTypeList(), "MinimumActivation, MinimumForce or UserDefined");
}

// The inputs of issue 12 that passed `sinew check` and then crashed or hung a later command
// are refused by the compiler itself, with the range and the unit.
TEST(Vocabulary, TheCompilerEnforcesTheRanges) {
    EXPECT_EQ(compileErrors(body()), "");
    EXPECT_NE(compileErrors(body("1", "0 1e200 0"))
                  .find("CenterOfMass (number 2) must be between -1e4 and 1e4 m, got 1e+200"),
              std::string::npos);
    EXPECT_NE(compileErrors(body("1", "0 0.1 0", "0 0 1e200"))
                  .find("Axis (number 3) must be between -1e6 and 1e6, got 1e+200"),
              std::string::npos);
    EXPECT_NE(compileErrors(body("1e12")).find("Mass must be > 0 and <= 1e9 kg, got 1e+12"),
              std::string::npos);
    EXPECT_NE(compileErrors(
                  body("1", "0 0.1 0", "0 0 1", "<SimulationDuration>1e300</SimulationDuration>"))
                  .find("SimulationDuration must be > 0 and <= 1e6 s, got 1e+300"),
              std::string::npos);
    EXPECT_NE(compileErrors(body("1", "0 0.1 0", "0 0 1", "<OutputInterval>1e-9</OutputInterval>"))
                  .find("OutputInterval must be >= 1e-6 and <= 1000 s, got 1e-09"),
              std::string::npos);
    // Each value within its range, but together too many samples.
    const std::string many = compileErrors(
        body("1", "0 0.1 0", "0 0 1",
             "<SimulationDuration>1e6</SimulationDuration><OutputInterval>1e-3</OutputInterval>"));
    EXPECT_NE(many.find("asks for 1000000001 samples, more than the 10000000 a run may record"),
              std::string::npos)
        << many;
}
