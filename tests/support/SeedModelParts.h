#pragma once
// Pieces of the seed's model that tests of several layers build models from: the seed's
// three force curves, a constant motor neuron, the tutorial's ten muscles.
#include <string>
#include <vector>

#include "sinew/model/DocumentEdits.h"
#include "sinew/model/Model.h"

namespace sinew::testing {

// The seed's three standard curves (spline indices 0, 1, 2).
inline void addStandardCurves(model::Model& m) {
    auto add = [&](const std::string& name, std::vector<double> xy) {
        std::vector<double> x, y;
        for (size_t i = 0; i + 1 < xy.size(); i += 2) {
            x.push_back(xy[i]);
            y.push_back(xy[i + 1]);
        }
        m.splines.push_back({name, model::NaturalCubicSpline(x, y), 0});
    };
    add("activeforcelengthcurve",
        {-5., 0., 0., 0., 4.01E-1, 0., 4.02E-1, 0., 4.035E-1, 0., 5.2725E-1, 2.2667E-1,
         6.2875E-1, 6.3667E-1, 7.1875E-1, 8.5667E-1, 8.6125E-1, 9.5E-1, 1.045, 9.9333E-1,
         1.2175, 7.7E-1, 1.4387, 2.4667E-1, 1.6187, 0., 1.62, 0., 1.621, 0., 2.2, 0., 5., 0.});
    add("passiveforcelengthcurve",
        {-5., 0., 9.98E-1, 0., 9.99E-1, 0., 1., 0., 1.1, 3.5E-2, 1.2, 1.2E-1, 1.3, 2.6E-1, 1.4,
         5.5E-1, 1.5, 1.17, 1.6, 2., 1.601, 2., 1.602, 2., 5., 2.});
    add("velocityforcecurve",
        {-1.,     0.,         -9.5E-1, 1.0417E-2, -9.E-1,  2.1739E-2, -8.5E-1, 3.4091E-2,
         -8.E-1,  4.7619E-2,  -7.5E-1, 6.25E-2,   -7.E-1,  7.8947E-2, -6.5E-1, 9.7222E-2,
         -6.E-1,  1.1765E-1,  -5.5E-1, 1.4062E-1, -5.E-1,  1.6667E-1, -4.5E-1, 1.9643E-1,
         -4.E-1,  2.3077E-1,  -3.5E-1, 2.7083E-1, -3.E-1,  3.1818E-1, -2.5E-1, 3.75E-1,
         -2.E-1,  4.4444E-1,  -1.5E-1, 5.3125E-1, -1.E-1,  6.4286E-1, -5.E-2,  7.9167E-1,
         0.,      1.,         5.E-2,   1.482,     1.E-1,   1.6016,    1.5E-1,  1.6558,
         2.E-1,   1.6867,     2.5E-1,  1.7068,    3.E-1,   1.7208,    3.5E-1,  1.7311,
         4.E-1,   1.7391,     4.5E-1,  1.7454,    5.E-1,   1.7505,    5.5E-1,  1.7547,
         6.E-1,   1.7583,     6.5E-1,  1.7614,    7.E-1,   1.764,     7.5E-1,  1.7663,
         8.E-1,   1.7683,     8.5E-1,  1.7701,    9.E-1,   1.7717,    9.5E-1,  1.7732,
         1.,      1.7745});
}

inline model::Neuron neuron(const std::string& name, double synapse) {
    model::Neuron n;
    n.name = name;
    n.synapse = synapse;
    n.hasConstantSynapse = true;
    return n;
}

// The tutorial's ten muscles as added to the three-link pendulum: name, two path points
// (body, x y z in its frame), OptimalFiberLength; the other values are MuscleSpec's defaults.
inline std::vector<model::MuscleSpec> tutorialMuscles() {
    struct Row {
        const char* name;
        const char* body1;
        model::Vector3 p1;
        const char* body2;
        model::Vector3 p2;
        double optimal;
    };
    const Row rows[] = {
        {"MuscleLink1A", "base", {-0.03, 0, 0}, "link1", {0, 0.12, 0}, 0.11},
        {"MuscleLink1B", "base", {0.03, 0, 0}, "link1", {0, 0.12, 0}, 0.11},
        {"MuscleLink2A", "link1", {-0.03, 0.24, 0}, "link2", {0, 0.12, 0}, 0.11},
        {"MuscleLink2B", "link1", {0.03, 0.24, 0}, "link2", {0, 0.12, 0}, 0.11},
        {"MuscleLink3A", "link2", {-0.03, 0.24, 0}, "link3", {0, 0.12, 0}, 0.11},
        {"MuscleLink3B", "link2", {0.03, 0.24, 0}, "link3", {0, 0.12, 0}, 0.11},
        {"MuscleLink12A", "base", {-0.03, 0, 0}, "link2", {-0.03, 0, 0}, 0.23},
        {"MuscleLink12B", "base", {0.03, 0, 0}, "link2", {0.03, 0, 0}, 0.23},
        {"MuscleLink23A", "link1", {-0.03, 0.24, 0}, "link3", {-0.03, 0, 0}, 0.23},
        {"MuscleLink23B", "link1", {0.03, 0.24, 0}, "link3", {0.03, 0, 0}, 0.23},
    };
    std::vector<model::MuscleSpec> out;
    for (const Row& r : rows) {
        model::MuscleSpec m;
        m.name = r.name;
        m.optimalFiberLength = r.optimal;
        m.path = {{r.body1, r.p1}, {r.body2, r.p2}};
        out.push_back(m);
    }
    return out;
}

}  // namespace sinew::testing
