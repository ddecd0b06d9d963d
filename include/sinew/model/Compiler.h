#pragma once
// Compiles a Document into a Model: typed, validated, references resolved. Never throws
// for a user mistake: everything wrong is a Diagnostic with file:line and the element.
#include <optional>
#include <string>

#include "sinew/io/Document.h"
#include "sinew/model/Diagnostic.h"
#include "sinew/model/Model.h"

namespace sinew::model {

struct [[nodiscard]] CompileResult {
    std::optional<Model> model;  // empty when there are errors
    Diagnostics diagnostics;     // errors and warnings, in file order
    bool ok() const { return model.has_value(); }
};

CompileResult compile(const io::Document& doc);

// Loads and compiles in one go; a malformed file is a diagnostic too.
struct LoadedModel {
    std::unique_ptr<io::Document> document;  // null when the XML could not be parsed
    CompileResult compiled;
};
LoadedModel loadModel(const std::string& path);

}  // namespace sinew::model
