#pragma once
// The long calls of sinew.Model (inspect, simulate, equilibrate, stability, render): each
// checks its arguments, runs the layers' code with the GIL released, and returns plain
// Python values and numpy arrays, keyed as the CLI's JSON where the CLI has the value.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <optional>
#include <string>

#include "ModelObject.h"

namespace sinew::python {

namespace py = pybind11;

// A 1-D numpy array of n values, value(i) each: a table's column.
template <class T, class F>
py::array_t<T> column(size_t n, F value) {
    py::array_t<T> a(static_cast<py::ssize_t>(n));
    T* out = a.mutable_data();
    for (size_t i = 0; i < n; ++i) out[i] = value(i);
    return a;
}

py::dict inspect(ModelObject& m);

struct SimulateArgs {
    std::optional<double> duration, interval, accuracy;  // default: the file's Parameters
    std::optional<std::string> integrator;
    std::optional<long> maxSteps;
    py::object progress;  // None, a bool (a line on stderr) or a callable(fraction)
};
py::dict simulate(ModelObject& m, const SimulateArgs& args);

py::dict equilibrate(ModelObject& m, const std::optional<std::string>& type,
                     const std::map<std::string, double>& ccost, bool apply);

py::dict stability(ModelObject& m);

struct RenderArgs {
    int width = 960, height = 540;
    std::string view = "default";
    std::map<std::string, std::string> prefs;  // NAME -> VALUE, as `sinew render --pref`
    bool legend = true;
    std::string highlight;
    int supersampling = 0;
    std::optional<std::string> path;  // also write a PNG
};
py::array_t<std::uint8_t> render(ModelObject& m, const RenderArgs& args);

}  // namespace sinew::python
