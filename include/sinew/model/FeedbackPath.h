#pragma once
// The PATH of a feedback synapse (<Synapse Type="treevalue" Name="PATH">): which quantity
// of the model it reads. Two spellings, names compared ignoring case:
//  - Neuromechanic's tree path, dot-separated tags with ['Attr=value'] picking a sibling:
//      .^^.NeuromechanicFile.Bodies.RigidBody['Name=link1'].DegreeOfFreedom['Name=link1rz'].State
//    (State or State[0]: the position; State[1]: the velocity), and ours for the rest:
//      ...Muscles.Muscle['Name=m'].Length | Velocity | FiberLength | Force | Activation
//      ...Neurons.Neuron['Name=n'].Output
//  - the short form: dof:NAME.position | dof:NAME.velocity,
//      muscle:NAME.length | velocity | fiber_length | force | activation, neuron:NAME.output
// Also the order in which a network's neurons are evaluated, and its algebraic loops.
#include <optional>
#include <string>
#include <vector>

#include "sinew/model/Model.h"

namespace sinew::model {

// The signal PATH names in `model`, or nullopt with a message for the user (what is wrong,
// the closest valid name or path).
std::optional<Signal> resolveFeedbackPath(const Model& model, const std::string& path,
                                          std::string* error);

// The short form of a signal: "dof:link1rz.position".
std::string shortPath(const Model& model, const Signal& s);
// Every signal of the model in its short form: what a synapse may read.
std::vector<std::string> feedbackSources(const Model& model);
// "rad", "m/s", "N", "" (unitless): the unit of a signal's value.
std::string signalUnit(const Model& model, const Signal& s);

// Whether the neuron's output, at this instant, depends on neuron `other`'s output at
// the same instant through the synapse: a synapse with no delay reading `other`'s output,
// or the activation or force of a muscle `other` drives without activation dynamics.
// Returns the neuron read (-1 when none).
int instantNeuronInput(const Model& model, const FeedbackSynapse& s);

// An order of the neurons in which each comes after every neuron its output depends on
// at the same instant (instantNeuronInput). When such dependencies form a loop, `loop`
// (optional) gets the neurons on one, in order, and the result is empty.
std::vector<int> neuronEvaluationOrder(const Model& model, std::vector<int>* loop = nullptr);

// True when any neuron has a feedback synapse; the longest and shortest positive delay
// (0 when none).
bool hasFeedback(const Model& model);
double longestDelay(const Model& model);
double shortestDelay(const Model& model);

}  // namespace sinew::model
