#pragma once
// The one way to build a Simulation from a compiled Model: nothing the model holds can make
// it throw, and a model that compiles but cannot be simulated is refused here, with the body
// or DOF to blame, in every command alike (`sinew check` runs the same checks).
#include <memory>

#include "sinew/dynamics/Simulation.h"
#include "sinew/model/Diagnostic.h"

namespace sinew::dynamics {

// Builds the Simulation and checks it at the model's state: Simbody accepts the bodies
// (mass properties that overflow are refused), the state can be evaluated, and the mass
// matrix of the unlocked DOFs is not singular or nearly so (checkMassMatrix). Never throws.
// On failure returns null and adds the errors, at the line of the body or DOF they are
// about, to diagnostics.
[[nodiscard]] std::unique_ptr<Simulation> makeSimulation(const model::Model& model,
                                                         model::Diagnostics& diagnostics);

// Errors for a mass matrix of the unlocked DOFs that is singular or nearly so at sim's
// state: a DOF that moves no inertia (mass without inertia turning about its centre of
// mass), or a combination of DOFs that moves none (two rotations about one axis), each named
// with its body. Added to diagnostics; returns false when there was one.
[[nodiscard]] bool checkMassMatrix(const Simulation& sim, model::Diagnostics& diagnostics);

}  // namespace sinew::dynamics
