// The log's text layout against the seed's lines, and the JSON's keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include "AnalysisModels.h"
#include "sinew/analysis/EquilibrationReport.h"
#include "sinew/dynamics/Simulation.h"

using namespace sinew;
using namespace sinew::analysis;
using namespace sinew::testing;

namespace {

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

std::string ltrim(const std::string& s) {
    const auto p = s.find_first_not_of(' ');
    return p == std::string::npos ? "" : s.substr(p);
}

// The seed's log lines (the tutorial page lost their leading blanks: compare trimmed).
const char* kSeedQp = R"(********************************************************************************
********************************************************************************
Minimize:           f = 0.5*([x-x0]'*Q*[x-x0]) + c'*[x-x0]
Subject to:         Aeq*x = beq
LB <= x <= UB
Muscle ------------------------------------- C ------- LB ------ UB ------ X ------
1                             MuscleLink1A     0.000     0.787    74.800     0.787
2                             MuscleLink1B     3.944     4.689    74.668     4.689
3                             MuscleLink2A     0.000     0.787    74.800    14.606
4                             MuscleLink2B     3.944     4.689    74.668     4.689
5                             MuscleLink3A     0.000     0.787    74.800     0.787
6                             MuscleLink3B     3.944     4.689    74.668     4.689
7                            MuscleLink12A     0.000     0.777    73.852     0.777
8                            MuscleLink12B     2.268     3.040    75.554    28.905
9                            MuscleLink23A     0.000     0.777    73.852     0.777
10                           MuscleLink23B     2.268     3.040    75.554     3.449
------------ F ------------
f =     128.9606
------------ AEQ' ------------
------------  BEQ ------------
7.52927    -39.05015     11.36277
------------ AEQ*X-BEQ ------------
0.00000      0.00000      0.00000
)";

const char* kSeedStability = R"(________________________________________________________________________________
********************************************************************************
************************** STABILITY ANALYSIS **********************************
********************************************************************************
There are 0 rigid body modes                 (RBM)
0 pure oscillatory pairs        (POM)
2 stable non-oscillatory modes  (SNM)
1 stable oscillatory pairs      (SOM)
2 UNstable non-oscillatory modes(UNM)
0 UNstable oscillatory pairs    (UOM)
________________________________________________________________________________
TYPE    EIGENVALUE          DoublingTime      Period   DampingRatio UndmpdNatFre
________________________________________________________________________________
UNM  4.10E+000 +  0.00E+000i   1.69E-001   Infinity   -1.00E+000   4.10E+000
UNM  7.62E-001 +  0.00E+000i   9.10E-001   Infinity   -1.00E+000   7.62E-001
SNM -4.82E+000 +  0.00E+000i  -1.44E-001   Infinity    1.00E+000   4.82E+000
SOM -6.41E+000 +  1.31E+001i  -1.08E-001   4.80E-001   4.40E-001   1.46E+001
SOM -6.41E+000 + -1.31E+001i  -1.08E-001   4.80E-001   4.40E-001   1.46E+001
SNM -1.94E+002 +  0.00E+000i  -3.57E-003   Infinity    1.00E+000   1.94E+002
________________________________________________________________________________
)";

// The seed's second states table (the one whose rows line up with its rulers).
const char* kSeedStates = R"(Index State                                  Value        Locked
==== ======================================= ============ ===
1                                    base1tx  0.000E+000 *
6                                    base1rz  0.000E+000 *
10                                   base1tx  0.000E+000 *
15                                   base1rz  0.000E+000 *
=====================================================================
)";

EquilibrationResult seedResult() {
    EquilibrationResult r;
    r.status = EquilibrationStatus::Solved;
    const char* names[] = {"MuscleLink1A",  "MuscleLink1B",  "MuscleLink2A",  "MuscleLink2B",
                           "MuscleLink3A",  "MuscleLink3B",  "MuscleLink12A", "MuscleLink12B",
                           "MuscleLink23A", "MuscleLink23B"};
    const double c[] = {0, 3.944, 0, 3.944, 0, 3.944, 0, 2.268, 0, 2.268};
    const double lb[] = {0.787, 4.689, 0.787, 4.689, 0.787, 4.689, 0.777, 3.040, 0.777, 3.040};
    const double ub[] = {74.8, 74.668, 74.8, 74.668, 74.8, 74.668, 73.852, 75.554, 73.852, 75.554};
    const double x[] = {0.787, 4.689, 14.606, 4.689, 0.787, 4.689, 0.777, 28.905, 0.777, 3.449};
    for (int i = 0; i < 10; ++i) {
        MuscleEquilibrium e;
        e.name = names[i];
        e.c = c[i], e.lb = lb[i], e.ub = ub[i], e.x = x[i];
        r.muscles.push_back(e);
    }
    r.f = 128.9606;
    r.Aeq = Eigen::MatrixXd(3, 0);
    r.beq = Eigen::Vector3d(7.52927, -39.05015, 11.36277);
    r.residual = Eigen::Vector3d(1e-14, -3e-13, 0);  // prints as 0.00000, never -0.00000
    return r;
}

}  // namespace

TEST(Report, ExponentFormatHasThreeDigits) {
    EXPECT_EQ(formatExponent(0.0, 3), "0.000E+000");
    EXPECT_EQ(formatExponent(-0.0, 3), "0.000E+000");
    EXPECT_EQ(formatExponent(-2.64, 3), "-2.640E+000");
    EXPECT_EQ(formatExponent(51.1, 3), "5.110E+001");
    EXPECT_EQ(formatExponent(3.5e-13, 3), "3.500E-013");
    EXPECT_EQ(formatExponent(1.5e100, 2), "1.50E+100");
    EXPECT_EQ(formatExponent(4.1, 2), "4.10E+000");
    EXPECT_EQ(formatExponent(-1.0 / 0.0, 2), "-Infinity");
    EXPECT_EQ(formatExponent(1.0 / 0.0, 2), "Infinity");
}

TEST(Report, StatesTableHasTheSeedsColumns) {
    std::vector<StateRow> rows = {{1, "base1tx", false, 0, true},
                                  {6, "base1rz", false, 0, true},
                                  {10, "base1tx", true, 0, true},
                                  {15, "base1rz", true, 0, true}};
    EXPECT_EQ(formatStatesTable(rows), kSeedStates);
    // An unlocked row has no star; a negative value keeps the column.
    const std::string t = formatStatesTable({{16, "link1rz", true, -2.64, false}});
    EXPECT_EQ(lines(t)[2], "16                                   link1rz -2.640E+000");
}

TEST(Report, QuadraticProgramBlockMatchesTheSeed) {
    const auto got = lines(formatQuadraticProgram(seedResult()));
    const auto want = lines(kSeedQp);
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(ltrim(got[i]), want[i]) << "line " << i;
    // Numbers in 13-wide columns, so AEQ' rows line up with BEQ.
    EXPECT_EQ(got[20], "      7.52927    -39.05015     11.36277");
}

TEST(Report, AeqIsPrintedTransposedOneRowPerMuscle) {
    EquilibrationResult r = seedResult();
    r.Aeq = Eigen::MatrixXd(3, 10);
    for (int j = 0; j < 10; ++j) r.Aeq.col(j) = Eigen::Vector3d(j, -j, 0.5 * j);
    const auto got = lines(formatQuadraticProgram(r));
    EXPECT_EQ(got[18], "------------ AEQ' ------------");
    EXPECT_EQ(got[19], "      0.00000      0.00000      0.00000");
    EXPECT_EQ(got[28], "      9.00000     -9.00000      4.50000");
    EXPECT_EQ(got[29], "------------  BEQ ------------");
}

TEST(Report, AeqNumbersAreWhatPrintfPrints) {
    // The QP block's numbers are printf's "%13.5f" (written by std::to_chars, which is
    // faster): every magnitude, halfway cases, and a negative value that rounds to zero
    // printed as +0.
    EquilibrationResult r = seedResult();
    std::mt19937 random(17);
    std::uniform_real_distribution<double> mantissa(-1, 1);
    std::uniform_int_distribution<int> exponent(-8, 12);
    const int n = 400;
    r.Aeq = Eigen::MatrixXd(3, n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < 3; ++i)
            r.Aeq(i, j) = mantissa(random) * std::pow(10.0, exponent(random));
    r.Aeq.col(0) << 0.125, 2.5e-6, -2.5e-6;  // exact halves: printf rounds them to even
    r.Aeq.col(1) << -4e-6, -6e-6, 1e300;
    const auto got = lines(formatQuadraticProgram(r));
    ASSERT_EQ(got[18], "------------ AEQ' ------------");
    for (int j = 0; j < n; ++j) {
        std::string want;
        for (int i = 0; i < 3; ++i) {
            std::vector<char> b(400);
            std::snprintf(b.data(), b.size(), "%13.5f", r.Aeq(i, j));
            std::string one = b.data();
            if (one.find_first_of("123456789") == std::string::npos &&
                one.find('-') != std::string::npos)
                std::snprintf(b.data(), b.size(), "%13.5f", 0.0), one = b.data();
            want += one;
        }
        EXPECT_EQ(got[19 + static_cast<size_t>(j)], want) << "column " << j;
    }
    EXPECT_EQ(got[20].substr(0, 26), "      0.00000     -0.00001");
}

TEST(Report, StabilityBlockMatchesTheSeed) {
    using C = std::complex<double>;
    Eigen::VectorXcd l(6);
    l << C(-194, 0), C(-6.41, 13.1), C(-6.41, -13.1), C(4.10, 0), C(0.762, 0), C(-4.82, 0);
    const std::string got = formatStability(classifyEigenvalues(l));
    const auto g = lines(got), w = lines(kSeedStability);
    ASSERT_EQ(g.size(), w.size()) << got;
    for (size_t i = 0; i < w.size(); ++i) EXPECT_EQ(ltrim(g[i]), w[i]) << "line " << i;
    // The mode rows are exact, leading blanks included.
    for (size_t i = 13; i < 19; ++i) EXPECT_EQ(g[i], w[i]);
}

TEST(Report, RigidBodyAndPureOscillatoryRows) {
    using C = std::complex<double>;
    Eigen::VectorXcd l(3);
    l << C(0, 0), C(0, 2), C(0, -2);
    const auto g = lines(formatStability(classifyEigenvalues(l)));
    EXPECT_EQ(g[4], "There are 1 rigid body modes                 (RBM)");
    EXPECT_EQ(g[5], "1 pure oscillatory pairs        (POM)");
    EXPECT_EQ(g[13], "POM  0.00E+000 +  2.00E+000i   Infinity    3.14E+000   0.00E+000   2.00E+000");
    EXPECT_EQ(g[14], "POM  0.00E+000 + -2.00E+000i   Infinity    3.14E+000   0.00E+000   2.00E+000");
    EXPECT_EQ(g[15], "RBM  0.00E+000 +  0.00E+000i   Infinity    Infinity          NaN   0.00E+000");
}

TEST(Report, ShippedModelLogHasTheBlocksInOrder) {
    if (!std::filesystem::exists(shippedMuscleModel())) FAIL();
    dynamics::Simulation sim(shippedAt(20));
    const EquilibrationResult r = equilibrate(sim);
    ASSERT_TRUE(r.solved());
    const StabilityReport st = analyzeStability(sim);
    const std::string log = formatEquilibrationLog(r, &st);
    const char* marks[] = {"Index State", "Minimize:", "Muscle ---", "f =", "AEQ'", " BEQ ",
                           "AEQ*X-BEQ", "Attempting to set muscles and neurons to equilibrium...",
                           "Index State", "STABILITY ANALYSIS", "TYPE    EIGENVALUE"};
    size_t at = 0;
    for (const char* m : marks) {
        const size_t p = log.find(m, at);
        ASSERT_NE(p, std::string::npos) << m << " missing or out of order";
        at = p + 1;
    }
    const auto l = lines(log);
    // 18 states (9 DOFs): the table before is rows 2..19; link1rz's acceleration row.
    EXPECT_EQ(l[17].substr(0, 44), "16                                   link1rz");
    // The seed's table to every printed digit.
    const auto want = lines(kSeedQp);
    for (size_t i = 6; i < 16; ++i) EXPECT_NE(log.find(want[i]), std::string::npos) << want[i];
    EXPECT_NE(log.find("      7.52927    -39.05015     11.36277"), std::string::npos);
    EXPECT_NE(log.find("      0.00000      0.00000      0.00000"), std::string::npos);
    EXPECT_NE(log.find("2 UNstable non-oscillatory modes(UNM)"), std::string::npos);
    EXPECT_NE(log.find("1 stable oscillatory pairs      (SOM)"), std::string::npos);
}

TEST(Report, JsonHasEveryKey) {
    if (!std::filesystem::exists(shippedMuscleModel())) FAIL();
    dynamics::Simulation sim(shippedAt(20));
    const EquilibrationResult r = equilibrate(sim);
    const StabilityReport st = analyzeStability(sim);
    const nlohmann::json j = nlohmann::json::parse(toJson(r, &st).dump());
    for (const char* k : {"status", "type", "states_before", "states_after", "muscles", "f", "aeq",
                          "beq", "residual", "stability"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["status"], "solved");
    EXPECT_EQ(j["type"], "MinimumActivation");
    ASSERT_EQ(j["states_before"].size(), 18u);
    EXPECT_EQ(j["states_before"][0]["kind"], "velocity");
    EXPECT_EQ(j["states_before"][9]["kind"], "acceleration");
    EXPECT_EQ(j["states_before"][15]["name"], "link1rz");
    EXPECT_EQ(j["states_before"][15]["locked"], false);
    EXPECT_EQ(j["states_before"][0]["index"], 1);
    ASSERT_EQ(j["muscles"].size(), 10u);
    for (const char* k : {"name", "neuron", "c", "lb", "ub", "x", "activation"})
        EXPECT_TRUE(j["muscles"][0].contains(k)) << k;
    EXPECT_EQ(j["muscles"][2]["name"], "MuscleLink2A");
    EXPECT_NEAR(j["muscles"][2]["x"].get<double>(), 14.606, 5e-4);
    ASSERT_EQ(j["aeq"].size(), 3u);     // one row per unlocked DOF
    EXPECT_EQ(j["aeq"][0].size(), 10u);  // one column per muscle
    EXPECT_EQ(j["beq"].size(), 3u);
    EXPECT_NEAR(j["beq"][1].get<double>(), -39.05015, 5e-6);
    for (const char* k : {"RBM", "POM", "SNM", "SOM", "UNM", "UOM"})
        EXPECT_TRUE(j["stability"]["counts"].contains(k)) << k;
    EXPECT_EQ(j["stability"]["counts"]["UNM"], 2);
    ASSERT_EQ(j["stability"]["modes"].size(), 6u);
    const auto& m0 = j["stability"]["modes"][0];
    for (const char* k : {"type", "re", "im", "doubling_time", "period", "damping_ratio",
                          "natural_frequency"})
        EXPECT_TRUE(m0.contains(k)) << k;
    EXPECT_TRUE(m0["period"].is_null());  // infinite
    EXPECT_EQ(m0["type"], "UNM");
}
