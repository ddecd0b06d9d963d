#pragma once
// A perturbation of <Environment><Perturbations>: a force or a moment applied to a body, or
// the prescribed motion of a locked DOF (a moving platform), each following a shape of time.
// The shape is a sum of rows of three numbers whose meaning depends on its type; its value
// and its first two time derivatives are computed in closed form, so a prescribed motion's
// acceleration is exact and a force's impulse is what the rows say.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "sinew/model/NaturalCubicSpline.h"

namespace sinew::model {

// In the order of Perturbation's Type choices in the vocabulary.
enum class PerturbationType { Force, Moment, Motion };
const char* toString(PerturbationType t);  // "Force", "Moment", "Motion"

// In the order of ShapeParameters' Type choices in the vocabulary; Spline is any spline's
// name from <Functions>.
enum class ShapeType { SquarePulse, GaussianPulse, SineWave, RampAndHold, Spline };

// One <ShapeParameters>: its rows add up.
//   SquarePulse   start (s), duration (s, >= 0), amplitude: amplitude on [start, start + duration)
//   GaussianPulse centre (s), standard deviation (s, >= 1e-6), amplitude (the peak)
//   SineWave      frequency (Hz, >= 0), phase (rad), amplitude: amplitude sin(2 pi f t + phase)
//   RampAndHold   start (s), duration (s, >= 1e-6), distance: from 0 to distance along the
//                 minimum-jerk curve 10 r^3 - 15 r^4 + 6 r^5 (r = (t - start) / duration),
//                 then held; velocity and acceleration are zero at both ends
//   Spline        delay (s), time scale (> 0), gain: gain S((t - delay) / scale)
struct PerturbationShape {
    ShapeType type = ShapeType::SquarePulse;
    int spline = -1;           // index into Model::splines when type is Spline
    NaturalCubicSpline curve;  // that spline's curve (a copy: the shape stands alone)
    std::vector<std::array<double, 3>> rows;
    int line = 0;
};

// A shape's value and its first and second time derivatives at one time.
struct ShapeValue {
    double value = 0, rate = 0, acceleration = 0;
};

struct Perturbation {
    std::string name;
    PerturbationType type = PerturbationType::Force;
    // Force and Moment: the body acted on (index into Model::bodies), and the frame of
    // direction and eqWrench (a body, or kGround).
    int body = -1;
    int frame = -1;
    Eigen::Vector3d direction{1, 0, 0};  // unit length, in `frame`
    Eigen::Vector3d point{0, 0, 0};      // Force: in `body`'s frame
    Eigen::Vector3d eqWrench{0, 0, 0};   // in `frame`: N (Force) or N m (Moment), always on
    // Motion: the DOF moved, in state order (Model::dofOrder); its position is its State
    // plus the shape's value.
    int dof = -1;
    std::vector<PerturbationShape> shapes;  // they add up
    int line = 0;
};

// The sum of the perturbation's shapes at time t. fromLeft: the limit from below at t,
// which differs only at a SquarePulse's edges (the pulse is then on over (start, end]):
// an integrator step that ends on an edge reads the values from before it.
ShapeValue evaluate(const Perturbation& p, double t, bool fromLeft = false);
ShapeValue evaluate(const PerturbationShape& s, double t, bool fromLeft = false);

// The times at which the value jumps (SquarePulse edges), sorted, without repeats. A run
// ends an integrator step on each, so that no step straddles one.
std::vector<double> jumpTimes(const Perturbation& p);

}  // namespace sinew::model
