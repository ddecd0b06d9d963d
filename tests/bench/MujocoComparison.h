#pragma once
// MuJoCo beside Sinew: the three-link pendulum without muscles (models/ in this folder, an
// .nmcb and its MJCF twin) integrated to t = 1 s from the same start by both, each at
// several accuracies (Sinew) or time steps (MuJoCo, RK4). Prints, for every run, the error
// of the final joint angles against a tight reference and the wall time, and the ratio of
// Sinew's time to MuJoCo's at an equal error of 1e-6 rad (interpolated in log-log).
#include <ostream>
#include <string>
#include <vector>

namespace sinew::bench {

// Prints the table to out; where Sinew was built without MuJoCo, one line saying so.
// integrators: the Sinew integrators to run (names of model::integratorNames()).
void compareWithMujoco(std::ostream& out, const std::vector<std::string>& integrators);

}  // namespace sinew::bench
