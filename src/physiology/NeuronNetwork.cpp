#include "sinew/physiology/NeuronNetwork.h"

#include <algorithm>
#include <cmath>

#include "sinew/model/FeedbackPath.h"
#include "sinew/physiology/MotorNeuron.h"

namespace sinew::physiology {

using model::Signal;
using model::SignalKind;

NeuronNetwork::NeuronNetwork(const model::Model& m) {
    neurons_.resize(m.neurons.size());
    for (size_t n = 0; n < m.neurons.size(); ++n) {
        const model::Neuron& mn = m.neurons[n];
        Neuron& nn = neurons_[n];
        nn.lower = mn.outputLower;
        nn.upper = mn.outputUpper;
        if (mn.activationTimeConstant) {
            nn.state = static_cast<int>(stateNeuron_.size());
            nn.timeConstant = *mn.activationTimeConstant;
            stateNeuron_.push_back(static_cast<int>(n));
        }
        for (const auto& fs : mn.feedback) {
            hasFeedback_ = true;
            Synapse s{fs.source, fs.gain, -1};
            if (fs.delay > 0) {
                auto it =
                    std::find_if(delayed_.begin(), delayed_.end(), [&](const DelayedInput& d) {
                        return d.source == fs.source && d.delay == fs.delay;
                    });
                if (it == delayed_.end()) {
                    auto c = std::find(channels_.begin(), channels_.end(), fs.source);
                    if (c == channels_.end()) c = channels_.insert(channels_.end(), fs.source);
                    delayed_.push_back(
                        {fs.source, fs.delay, static_cast<int>(c - channels_.begin())});
                    it = delayed_.end() - 1;
                }
                s.delayed = static_cast<int>(it - delayed_.begin());
            }
            nn.synapses.push_back(s);
        }
    }
    for (const auto& mu : m.muscles) muscleNeuron_.push_back(mu.neuron);
    order_ = model::neuronEvaluationOrder(m);
    if (order_.size() != neurons_.size()) {  // a loop the compiler reports: file order
        order_.clear();
        for (int n = 0; n < neuronCount(); ++n) order_.push_back(n);
    }
    for (const auto& d : delayed_) {
        longest_ = std::max(longest_, d.delay);
        shortest_ = shortest_ == 0 ? d.delay : std::min(shortest_, d.delay);
        steadyIterates_ = steadyIterates_ || dependsOnOutputs(d.source);
    }
}

bool NeuronNetwork::dependsOnOutputs(const Signal& s) const {
    switch (s.kind) {
        case SignalKind::NeuronOutput:
        case SignalKind::MuscleForce: return true;
        case SignalKind::MuscleActivation: {
            const int n = s.index >= 0 && s.index < muscleCount() ? muscleNeuron_[s.index] : -1;
            return n >= 0 && neurons_[n].state < 0;
        }
        default: return false;
    }
}

double NeuronNetwork::muscleActivation(int muscle, const NetworkState& state) const {
    const int n = muscleNeuron_[muscle];
    return n < 0 ? 0.0 : state.activation[n];
}

double NeuronNetwork::muscleForce(int muscle, const SensorReadings& now,
                                  const NetworkState& state) const {
    return now.activeForce[muscle] * muscleActivation(muscle, state) + now.passiveForce[muscle];
}

double NeuronNetwork::signal(const Signal& s, const SensorReadings& now,
                             const NetworkState& state) const {
    const auto i = static_cast<size_t>(s.index);
    switch (s.kind) {
        case SignalKind::DofPosition: return now.dofPosition[i];
        case SignalKind::DofVelocity: return now.dofVelocity[i];
        case SignalKind::MuscleLength: return now.muscleLength[i];
        case SignalKind::MuscleVelocity: return now.muscleVelocity[i];
        case SignalKind::MuscleFiberLength: return now.fiberLength[i];
        case SignalKind::MuscleForce: return muscleForce(s.index, now, state);
        case SignalKind::MuscleActivation: return muscleActivation(s.index, state);
        case SignalKind::NeuronOutput: return state.output[i];
    }
    return 0;
}

void NeuronNetwork::pass(const SensorReadings& now, const double* constants, const double* delayed,
                         NetworkState& out) const {
    for (int n : order_) {
        const Neuron& nn = neurons_[n];
        double sum = constants[n];
        for (const Synapse& s : nn.synapses)
            sum += s.gain * (s.delayed >= 0 ? delayed[s.delayed] : signal(s.source, now, out));
        out.input[n] = sum;
        out.output[n] = motorNeuronOutput(sum, nn.lower, nn.upper);
        if (nn.state < 0) out.activation[n] = out.output[n];
    }
}

void NeuronNetwork::evaluate(const SensorReadings& now, const double* constants,
                             const double* states, const double* delayed, NetworkState& out) const {
    const auto n = static_cast<size_t>(neuronCount());
    const bool warm = out.output.size() == n && out.activation.size() == n;
    out.input.resize(n);
    out.output.resize(n);
    out.activation.resize(n);
    if (!warm)
        for (size_t k = 0; k < n; ++k)
            out.output[k] = out.activation[k] =
                motorNeuronOutput(constants[k], neurons_[k].lower, neurons_[k].upper);
    for (size_t k = 0; k < n; ++k)
        if (neurons_[k].state >= 0) out.activation[k] = states[neurons_[k].state];
    if (delayed || delayed_.empty()) {
        pass(now, constants, delayed, out);
        return;
    }
    // The present held constant: each delayed input reads its source now. When sources
    // depend on neuron outputs that is a fixed point, iterated from out's values.
    thread_local std::vector<double> present, before;
    present.resize(delayed_.size());
    const int passes = steadyIterates_ ? 200 : 1;
    for (int p = 0; p < passes; ++p) {
        for (size_t k = 0; k < delayed_.size(); ++k)
            present[k] = signal(delayed_[k].source, now, out);
        before = out.output;
        pass(now, constants, present.data(), out);
        double change = 0;
        for (size_t k = 0; k < n; ++k)
            change =
                std::max(change, std::abs(out.output[k] - before[k]) / (1 + std::abs(before[k])));
        if (change < 1e-15) break;
    }
}

}  // namespace sinew::physiology
