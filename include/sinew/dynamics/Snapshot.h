#pragma once
// A plain picture of a Simulation's current state: every body's global pose and every
// muscle's global path with its force and activation. The render layer builds its Scene
// from this, so it never needs Simbody types.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace sinew::dynamics {

struct BodySnapshot {
    std::string name;
    std::string parent;               // parent body name, or "ground"
    Eigen::Vector3d origin;           // body frame origin, global frame
    Eigen::Matrix3d rotation;         // body frame axes in the global frame (columns)
    Eigen::Vector3d centerOfMass;     // global frame
    double mass = 0;
    Eigen::Matrix3d inertia;          // about the centre of mass, body axes
    Eigen::Vector3d jointLocation;    // where the body attaches to its parent, global frame
    std::vector<Eigen::Vector3d> childJointLocations;  // global frame, one per child body
};

struct MuscleSnapshot {
    std::string name;
    std::vector<Eigen::Vector3d> path;  // path points, global frame
    double maxForce = 0;                 // F_max (N)
    double force = 0;                    // current tension (N)
    double activation = 0;               // motor neuron output, 0..1
};

// A force or a moment acting on a body now, for drawing: a perturbation whose load is not
// zero at this time (its EqWrench plus its shape's value), or the mouse push of the GUI.
struct LoadSnapshot {
    std::string name;                 // the perturbation's, or "mouse push"
    bool moment = false;              // false: a force (N); true: a moment (N m)
    bool interactive = false;         // the mouse push (Simulation::setPush)
    Eigen::Vector3d point{0, 0, 0};   // global: a force's application point; a moment's
                                      // body's centre of mass
    Eigen::Vector3d vector{0, 0, 0};  // global: N or N m
};

struct Snapshot {
    double time = 0;
    std::vector<BodySnapshot> bodies;   // in file order
    std::vector<MuscleSnapshot> muscles;  // in file order
    Eigen::Vector3d gravity{0, -9.80665, 0};
    double muscleSpecificTension = 225000;  // Parameters/MuscleSpecificTension (N/m^2)
    std::vector<LoadSnapshot> loads;        // those acting now (not zero), file order
    // How far the Motion perturbations of translation DOFs have moved the bodies they carry
    // from their held positions (global, m): the moving floor; the grid moves with it.
    Eigen::Vector3d floorOffset{0, 0, 0};
};

}  // namespace sinew::dynamics
