// Recording: the CSV and .nmco (Dynamic element) forms round-trip exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "TestModels.h"
#include "sinew/dynamics/Recording.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"

using namespace sinew;
using namespace sinew::dynamics;
using namespace sinew::testing;

namespace {

Recording shortRun() {
    Simulation sim(threeLinkMuscles(0.3, -0.2, 0.1));
    SimulationSettings set;
    set.duration = 0.05;
    const auto r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Completed);
    return makeRecording(sim.model(), r.samples);
}

std::string tempPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("sinew-dyn-" + std::to_string(::getpid()) + "-" + name))
        .string();
}

}  // namespace

TEST(Recording, ColumnsInTheDocumentedOrder) {
    const auto cols = recordingColumns(threeLinkMuscles(0, 0, 0));
    ASSERT_EQ(cols.size(), 1u + 9 + 9 + 10 + 10 + 10);
    EXPECT_EQ(cols[0], "time");
    EXPECT_EQ(cols[1], "base1tx");
    EXPECT_EQ(cols[9], "link3rz");
    EXPECT_EQ(cols[10], "base1tx_velocity");
    EXPECT_EQ(cols[19], "MuscleLink1A_force");
    EXPECT_EQ(cols[29], "MuscleLink1A_activation");
    EXPECT_EQ(cols[38], "MuscleLink23B_activation");
    EXPECT_EQ(cols[39], "NeuronLink1A_output");
    EXPECT_EQ(cols.back(), "NeuronLink23B_output");
}

TEST(Recording, CsvRoundTripsExactly) {
    const Recording rec = shortRun();
    ASSERT_EQ(rec.rows.size(), 6u);
    EXPECT_DOUBLE_EQ(rec.rows[0][rec.column("link1rz")], 0.3);
    EXPECT_DOUBLE_EQ(rec.rows[0][rec.column("MuscleLink1A_activation")], 0.11);
    const std::string path = tempPath("run.csv");
    std::string error;
    ASSERT_TRUE(writeCsv(path, rec, &error)) << error;
    Recording back;
    ASSERT_TRUE(readCsv(path, back, &error)) << error;
    EXPECT_EQ(back.columns, rec.columns);
    EXPECT_EQ(back.rows, rec.rows);  // bit-exact doubles
    std::remove(path.c_str());
}

TEST(Recording, CsvParseErrorsSayWhere) {
    Recording r;
    std::string error;
    EXPECT_FALSE(parseCsv("time,a\n0,1\n0.1\n", r, &error));
    EXPECT_NE(error.find("line 3"), std::string::npos) << error;
    EXPECT_FALSE(parseCsv("time,a\n0,x\n", r, &error));
    EXPECT_NE(error.find("'x'"), std::string::npos) << error;
    EXPECT_TRUE(parseCsv("time,a\r\n0,1\r\n", r, &error)) << error;
    EXPECT_EQ(r.rows.size(), 1u);
}

TEST(Recording, DynamicElementRoundTripsAndReplacesTheOldOne) {
    const Recording rec = shortRun();
    io::Document doc;
    io::LoadError le;
    ASSERT_TRUE(doc.loadString(
        "<NeuromechanicFile><Bodies/><Dynamic><Old/></Dynamic><Unknown a='1'/></NeuromechanicFile>",
        "mem.nmcb", &le))
        << le.message;
    setDynamic(doc, rec);
    setDynamic(doc, rec);
    EXPECT_EQ(io::children(doc.root(), "Dynamic").size(), 1u);
    EXPECT_NE(io::firstChild(doc.root(), "Unknown"), nullptr);  // the rest is kept

    io::Document again;
    ASSERT_TRUE(again.loadString(doc.toString(), "mem.nmco", &le)) << le.message;
    Recording back;
    std::string error;
    ASSERT_TRUE(readDynamic(again, back, &error)) << error;
    EXPECT_EQ(back.columns, rec.columns);
    EXPECT_EQ(back.rows, rec.rows);
}

TEST(Recording, SaveNmcoLeavesTheDocumentAlone) {
    const Recording rec = shortRun();
    io::Document doc;
    io::LoadError le;
    ASSERT_TRUE(doc.loadString("<NeuromechanicFile><Bodies/></NeuromechanicFile>", "m.nmcb", &le));
    const std::string path = tempPath("run.nmco");
    std::string error;
    ASSERT_TRUE(saveNmco(doc, rec, path, &error)) << error;
    EXPECT_EQ(io::firstChild(doc.root(), "Dynamic"), nullptr);
    io::Document file;
    ASSERT_TRUE(file.loadFile(path, &le)) << le.message;
    Recording back;
    ASSERT_TRUE(readDynamic(file, back, &error)) << error;
    EXPECT_EQ(back.rows, rec.rows);
    std::remove(path.c_str());
}

TEST(Recording, MalformedDynamicIsAnError) {
    io::Document doc;
    io::LoadError le;
    ASSERT_TRUE(doc.loadString("<NeuromechanicFile><Dynamic><Columns>time a</Columns>"
                               "<Samples>0 1 2</Samples></Dynamic></NeuromechanicFile>",
                               "m.nmco", &le));
    Recording r;
    std::string error;
    EXPECT_FALSE(readDynamic(doc, r, &error));
    EXPECT_NE(error.find("multiple"), std::string::npos) << error;
}

TEST(Recording, SamplesComeBackExactlyInAnyColumnOrder) {
    const model::Model m = threeLinkMuscles(0.3, -0.2, 0.1);
    Simulation sim(m);
    SimulationSettings set;
    set.duration = 0.05;
    const auto run = Simulator(set).run(sim);
    ASSERT_EQ(run.status, RunStatus::Completed);
    Recording rec = makeRecording(m, run.samples);
    // Reverse the columns (and every row with them), and add one nobody asked for.
    std::reverse(rec.columns.begin(), rec.columns.end());
    rec.columns.push_back("Extra");
    for (auto& row : rec.rows) {
        std::reverse(row.begin(), row.end());
        row.push_back(42);
    }
    std::vector<Sample> back;
    std::string error;
    ASSERT_TRUE(samplesFromRecording(m, rec, back, &error)) << error;
    ASSERT_EQ(back.size(), run.samples.size());
    for (size_t i = 0; i < back.size(); ++i) {
        EXPECT_EQ(back[i].time, run.samples[i].time);
        EXPECT_EQ(back[i].positions, run.samples[i].positions);
        EXPECT_EQ(back[i].velocities, run.samples[i].velocities);
        EXPECT_EQ(back[i].forces, run.samples[i].forces);
        EXPECT_EQ(back[i].activations, run.samples[i].activations);
    }
}

TEST(Recording, SamplesThatDoNotFitTheModelAreRefused) {
    const model::Model m = threeLinkMuscles(0, 0, 0);
    const Recording good = shortRun();
    std::vector<Sample> out;
    std::string error;

    Recording missing = good;
    missing.columns[missing.column("link2rz_velocity")] = "renamed";
    EXPECT_FALSE(samplesFromRecording(m, missing, out, &error));
    EXPECT_NE(error.find("'link2rz_velocity'"), std::string::npos) << error;

    Recording backwards = good;
    std::swap(backwards.rows[1], backwards.rows[2]);
    EXPECT_FALSE(samplesFromRecording(m, backwards, out, &error));
    EXPECT_NE(error.find("sample 3: the time does not increase"), std::string::npos) << error;

    Recording twice = good;
    twice.columns[3] = "TIME";
    EXPECT_FALSE(samplesFromRecording(m, twice, out, &error));
    EXPECT_NE(error.find("the column 'TIME' appears twice"), std::string::npos) << error;

    Recording nan = good;
    nan.rows[1][nan.column("MuscleLink2A_force")] = std::nan("");
    EXPECT_FALSE(samplesFromRecording(m, nan, out, &error));
    EXPECT_NE(error.find("sample 2: MuscleLink2A_force is not a number"), std::string::npos) << error;
    EXPECT_TRUE(out.empty());  // untouched by the failures
}
