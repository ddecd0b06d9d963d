#pragma once
// Writes values back into the Document by name, creating the element when the file
// lacks it, so a save keeps them. Returns false when the named object does not exist.
#include <string>
#include <vector>

#include "sinew/io/Document.h"

namespace sinew::model {

// <DegreeOfFreedom Name=dof><State>position velocity</State>
bool setDofState(io::Document& doc, const std::string& dof, double position, double velocity);
// <DegreeOfFreedom Name=dof><Locked>true|false</Locked>
bool setDofLocked(io::Document& doc, const std::string& dof, bool locked);
// <Neuron Name=neuron><Synapse Type="constant">value ...</Synapse> (first number replaced)
bool setNeuronSynapse(io::Document& doc, const std::string& neuron, double value);
// <Neuron Name=neuron><EqCCost>value</EqCCost>
bool setNeuronEqCCost(io::Document& doc, const std::string& neuron, double value);
// <Neuron Name=neuron><EqBounds>lower upper</EqBounds>
bool setNeuronEqBounds(io::Document& doc, const std::string& neuron, double lower, double upper);
// <Neuron Name=neuron><EqQCost>value</EqQCost>
bool setNeuronEqQCost(io::Document& doc, const std::string& neuron, double value);
// <Parameters><EquilibrationType>type</EquilibrationType>
void setEquilibrationType(io::Document& doc, const std::string& type);
// <Parameters><tag>text</tag> (Parameters created when missing); false without a root.
bool setParameter(io::Document& doc, const char* tag, const std::string& text);

struct DofValue {
    std::string dof;
    double position = 0, velocity = 0;
};
// Adds (or replaces) <Posture Name=name>position velocity</Posture> in each listed DOF;
// false when none of them exists. Recalling a posture is setDofState with its values.
bool storePosture(io::Document& doc, const std::string& name, const std::vector<DofValue>& values);

// Renames a named element (its Name attribute) and every reference to it: a RigidBody in
// every Parent attribute (FrameLocation, path points), a Neuron in every muscle's
// MotorNeuron, a Spline in every muscle's FunctionReferences, a DOF or muscle in the
// column names of recorded samples (<Dynamic><Columns>); references match ignoring case,
// as the compiler does. False with a message, the Document untouched, when the new
// name is empty, holds whitespace, is "ground" for a body, or is taken by a sibling of the
// same tag.
bool renameElement(io::Document& doc, tinyxml2::XMLElement* e, const std::string& newName,
                   std::string* error);

// Replaces an element's attributes other than Name with those in text, written as the
// tree shows them: `Parent="ground" Type="Rotation"` (an attribute left out is removed;
// values in '...' or "...", with &quot; &apos; &amp; &lt; &gt; decoded).
// False with a message, the element untouched, when the text is not name="value" pairs.
bool setAttributesFromText(tinyxml2::XMLElement* e, const std::string& text, std::string* error);

// Shortest round-trip text for a number ("0.11", "1e-07").
std::string formatNumber(double v);

}  // namespace sinew::model
