#pragma once
// A model's neurons as a network. A neuron's output is the sum of its synapses (its constant
// synapse plus, for each feedback synapse, gain x its source, delay seconds ago) saturated
// into OutputBounds. A muscle's activation is its motor neuron's output or, with an
// ActivationTimeConstant T, an activation state a following it: da/dt = (output - a) / T.
// Evaluated at one instant from what the sensors read then and the delayed inputs; plain
// numbers, no Simbody (the dynamics layer reads the sensors and keeps the past).
#include <vector>

#include "sinew/model/Model.h"

namespace sinew::physiology {

// What the model's sensors read at one instant.
struct SensorReadings {
    std::vector<double> dofPosition, dofVelocity;                   // every DOF, state order
    std::vector<double> muscleLength, muscleVelocity, fiberLength;  // every muscle
    // Each muscle's force law at its present length and rate: F = activeForce a + passiveForce.
    std::vector<double> activeForce, passiveForce;
};

// The network at one instant, per neuron.
struct NetworkState {
    std::vector<double> input;       // the sum of the synapses, before saturation
    std::vector<double> output;      // saturated into OutputBounds
    std::vector<double> activation;  // what its muscle's activation is: output or the state
};

class NeuronNetwork {
public:
    // One per distinct (source, delay) that synapses read with a delay > 0.
    struct DelayedInput {
        model::Signal source;
        double delay = 0;
        int channel = 0;  // its source among channels()
    };

    NeuronNetwork() = default;
    explicit NeuronNetwork(const model::Model& m);

    int neuronCount() const { return static_cast<int>(neurons_.size()); }
    int muscleCount() const { return static_cast<int>(muscleNeuron_.size()); }
    int neuronOf(int muscle) const { return muscleNeuron_[muscle]; }
    const std::vector<DelayedInput>& delayedInputs() const { return delayed_; }
    // The distinct signals read with a delay: what the past must hold.
    const std::vector<model::Signal>& channels() const { return channels_; }
    double longestDelay() const { return longest_; }
    double shortestDelay() const { return shortest_; }  // > 0, or 0 when no delay
    bool hasFeedback() const { return hasFeedback_; }

    // Neurons with activation dynamics, in model order: their activation states.
    int activationStateCount() const { return static_cast<int>(stateNeuron_.size()); }
    int activationStateNeuron(int state) const { return stateNeuron_[state]; }
    int activationStateOf(int neuron) const { return neurons_[neuron].state; }
    double activationTimeConstant(int neuron) const { return neurons_[neuron].timeConstant; }

    // Every neuron at one instant. constants: each neuron's constant synapse; states: each
    // activation state; delayed: each delayed input's value, or null for the present held
    // constant (every delayed input reads its source now; when those sources depend on
    // neurons the outputs are iterated to a fixed point, starting from out's values).
    void evaluate(const SensorReadings& now, const double* constants, const double* states,
                  const double* delayed, NetworkState& out) const;

    // Values at the instant `now` and `state` describe.
    double signal(const model::Signal& s, const SensorReadings& now,
                  const NetworkState& state) const;
    double muscleActivation(int muscle, const NetworkState& state) const;
    double muscleForce(int muscle, const SensorReadings& now, const NetworkState& state) const;
    // Whether a signal depends on neuron outputs (force, activation, output) or only on
    // the mechanical state (DOFs, muscle lengths) and activation states.
    bool dependsOnOutputs(const model::Signal& s) const;

private:
    struct Synapse {
        model::Signal source;
        double gain = 0;
        int delayed = -1;  // index into delayed_, -1 for no delay
    };
    struct Neuron {
        std::vector<Synapse> synapses;
        double lower = 0, upper = 1;
        int state = -1;  // activation state, -1: none
        double timeConstant = 0;
    };
    void pass(const SensorReadings& now, const double* constants, const double* delayed,
              NetworkState& out) const;

    std::vector<Neuron> neurons_;
    std::vector<int> order_;         // evaluation order (FeedbackPath.h)
    std::vector<int> muscleNeuron_;  // per muscle, -1: none
    std::vector<int> stateNeuron_;
    std::vector<DelayedInput> delayed_;
    std::vector<model::Signal> channels_;
    double longest_ = 0, shortest_ = 0;
    bool hasFeedback_ = false;
    bool steadyIterates_ = false;  // a delayed input reads a neuron-dependent signal
};

}  // namespace sinew::physiology
