#pragma once
// The shipped models (models/) as Documents, and the Model compiled from one, for the tests
// of edits: a load or compile failure fails the test that asked, with the first diagnostic.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"

namespace sinew::testing {

inline std::unique_ptr<io::Document> loadShipped(const std::string& file) {
    auto doc = std::make_unique<io::Document>();
    io::LoadError e;
    EXPECT_TRUE(doc->loadFile(std::string(SINEW_MODELS) + "/" + file, &e)) << e.message;
    return doc;
}

// The compiled Model; an empty one (and a failure) when the Document does not compile.
inline model::Model compiled(const io::Document& doc) {
    model::CompileResult r = model::compile(doc);
    EXPECT_TRUE(r.ok()) << (r.diagnostics.items().empty() ? ""
                                                          : r.diagnostics.items().front().format());
    return r.ok() ? *r.model : model::Model{};
}

}  // namespace sinew::testing
