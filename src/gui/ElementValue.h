#pragma once
// What kind of value a body-file element holds, so the model tree can offer the right editor:
// a check box for booleans, a drop-down for enumerations and references, text for numbers and
// vectors. Elements whose content is other elements hold no value.
#include <QString>
#include <QStringList>
#include <tinyxml2.h>

#include "sinew/model/Model.h"

namespace sinew::gui {

enum class ValueKind { None, Text, Boolean, Choice };

struct ElementValue {
    ValueKind kind = ValueKind::None;
    QString text;         // whitespace collapsed to single spaces
    QStringList choices;  // Choice: every allowed value
};

// `model` (may be null) supplies the names a reference may take (neurons, splines).
ElementValue elementValue(const tinyxml2::XMLElement* e, const model::Model* model);

// The element's own text with runs of whitespace collapsed (what the tree shows).
QString simplifiedText(const tinyxml2::XMLElement* e);

// Attributes other than Name, as `Parent="ground" Type="Rotation"` (& as &amp;, single quotes
// around a value that holds a double quote, &quot; when it holds both): the text
// model::setAttributesFromText reads back.
QString attributesText(const tinyxml2::XMLElement* e);

// The tag and, for a named element, its name: "RigidBody [link1]"; a perturbation's shape
// shows its type: "ShapeParameters [SquarePulse]".
QString elementLabel(const tinyxml2::XMLElement* e);

// <Perturbation><ShapeParameters>: its type (Type, or the original's Parent), "" when none.
bool isPerturbationShape(const tinyxml2::XMLElement* e);
QString shapeType(const tinyxml2::XMLElement* e);
// What a Perturbation's row shows (its value column, not editable): "Force on link3:
// SquarePulse", "Motion of base1tx: RampAndHold + SineWave".
QString perturbationSummary(const tinyxml2::XMLElement* e);

}  // namespace sinew::gui
