#pragma once
// The body file's vocabulary: every element and attribute Sinew reads, where it may appear,
// what its text holds (how many numbers, in what range and unit; a choice among names; a
// reference to another object), whether it is required, and its default. The one source
// of truth that the compiler validates against, the GUI's tree editor offers drop-downs and
// check boxes from, and a test keeps docs/body-file.md complete with.
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sinew::model {

// What an element's text holds.
enum class Content {
    Elements,     // only child elements: a section or an object
    Numbers,      // whitespace-separated numbers (ElementSpec::count, columns, range)
    Boolean,      // true/false or 1/0, any case
    Choice,       // one of ElementSpec::choices, any case
    Reference,    // the name of another object (ElementSpec::refers)
    Kept,         // known to the format, not used by Sinew: kept in the file, not read
    Unsupported,  // like Kept, with one warning: the model will not behave as the original
    Reserved,     // engine-filled (Internal, Dynamic): skipped on input
};

// What a Reference (or a Parent attribute) names.
enum class Refers { Nothing, Body, BodyOrGround, Spline, Neuron, FeedbackSource, Dof };

enum class Occurs { Optional, Required, Repeated };

// Allowed values of every number of an element: finite, and within [min, max] (or the open
// ends). The bounds keep products and sums in the dynamics far from overflow and state
// what makes physical sense for a musculoskeletal model in SI units.
struct Range {
    double min = -std::numeric_limits<double>::max();
    double max = std::numeric_limits<double>::max();
    bool minOpen = false;  // true: min itself is excluded ("> 0")
    bool maxOpen = false;

    bool contains(double v) const;
    // "> 0 and <= 1e6", "in [0, 1.5708)", "between -1e4 and 1e4"
    std::string describe() const;
};

// One number of an element whose numbers mean different things (a synapse's gain and delay).
struct NumberField {
    std::string_view name;
    Range range;
    std::string_view unit;
};

struct AttributeSpec {
    std::string_view name;
    Content content = Content::Choice;  // Choice or Reference
    std::vector<std::string_view> choices;
    Refers refers = Refers::Nothing;
    bool required = false;
    std::string_view meaning;
};

struct ElementSpec {
    std::string_view parent;  // the parent's tag; "NeuromechanicFile" for sections
    std::string_view tag;     // spelt as the format spells it
    // The Type attribute this entry describes, "" for any: an element whose content differs
    // by type (Synapse) has one entry per type.
    std::string_view type;
    Content content = Content::Elements;
    int count = 0;    // Numbers: exactly this many; 0: any number of rows of `columns`
    int columns = 1;  // Numbers: numbers per row (control points: 2)
    Range range;      // every number, unless fields are given
    std::vector<NumberField> fields;  // Numbers: number i is fields[i] (count == fields.size())
    std::string_view unit;            // "kg", "m", "rad or m", "" (unitless)
    std::vector<std::string_view> choices;  // Choice, in the order of the matching enum
    Refers refers = Refers::Nothing;
    Occurs occurs = Occurs::Optional;
    std::string_view defaultValue;  // as text; "" when none
    std::vector<AttributeSpec> attributes;
    bool named = false;  // has a required Name attribute, unique within its kind
    std::string_view meaning;

    const AttributeSpec* attribute(std::string_view name) const;  // any case
    bool required() const { return occurs == Occurs::Required; }
};

// Every element, parents before their children.
const std::vector<ElementSpec>& vocabulary();
// The spec of <tag> inside <parent> (both any case); null when the format has none. With a
// type, the entry for that Type attribute (any case) when the element has one per type.
const ElementSpec* findElement(std::string_view parent, std::string_view tag);
const ElementSpec* findElement(std::string_view parent, std::string_view tag,
                               std::string_view type);
// The specs of the children <parent> may have, in vocabulary order.
std::vector<const ElementSpec*> childrenOf(std::string_view parent);
// The canonical spelling of `text` among `spec`'s choices (any case), or nullopt.
std::optional<std::string_view> matchChoice(const ElementSpec& spec, std::string_view text);
std::optional<std::string_view> matchChoice(const AttributeSpec& spec, std::string_view text);
// "A, B or C"
std::string listChoices(const std::vector<std::string_view>& choices);

// The element spec at a tag path, e.g. element("Parameters", "Integrator"); throws
// InternalError (SINEW_ASSERT: a bug, never user input) when the vocabulary lacks it.
const ElementSpec& element(std::string_view parent, std::string_view tag);

// The most samples a run may record: the model's SimulationDuration / OutputInterval and the
// command line's --duration / --interval are refused beyond it (with the memory estimate),
// before anything is allocated.
inline constexpr double kMaxSamples = 1e7;

}  // namespace sinew::model
