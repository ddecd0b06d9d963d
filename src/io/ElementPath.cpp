#include "sinew/io/ElementPath.h"

#include <algorithm>
#include <cstring>

#include "sinew/io/Document.h"

namespace sinew::io {

namespace {

using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

std::optional<std::string> nameAttribute(const XMLElement* e) {
    if (const char* name = attribute(e, "Name")) return std::string(name);
    return std::nullopt;
}

// Exact spelling: a path is taken from the tree it is resolved in, or from a copy of it.
bool matches(const XMLElement* e, const std::string& tag, const std::optional<std::string>& name) {
    return tag == e->Name() && nameAttribute(e) == name;
}

// Node is XMLNode or const XMLNode: one walk for both resolve()s.
template <class Node>
auto find(Node* top, const std::vector<ElementPath::Step>& steps) -> decltype(top->ToElement()) {
    Node* at = top;
    for (const auto& step : steps) {
        decltype(top->ToElement()) hit = nullptr;
        int k = 0;
        for (auto* c = at->FirstChildElement(); c && !hit; c = c->NextSiblingElement())
            if (matches(c, step.tag, step.name) && k++ == step.index) hit = c;
        if (!hit) return nullptr;
        at = hit;
    }
    return at == top ? nullptr : at->ToElement();
}

}  // namespace

ElementPath ElementPath::of(const XMLElement* e) {
    ElementPath path;
    const XMLNode* n = e;
    for (; n && n->ToElement(); n = n->Parent()) {
        const XMLElement* el = n->ToElement();
        Step step{el->Name(), nameAttribute(el), 0};
        for (const auto* s = el->PreviousSiblingElement(); s; s = s->PreviousSiblingElement())
            step.index += matches(s, step.tag, step.name);
        path.steps_.push_back(std::move(step));
    }
    if (!n || !n->ToDocument()) return {};  // not in a document
    std::reverse(path.steps_.begin(), path.steps_.end());
    return path;
}

XMLElement* ElementPath::resolve(Document& doc) const { return find<XMLNode>(&doc.xml(), steps_); }

const XMLElement* ElementPath::resolve(const Document& doc) const {
    return find<const XMLNode>(&doc.xml(), steps_);
}

std::string ElementPath::toString() const {
    std::string out;
    for (const auto& step : steps_) {
        if (!out.empty()) out += '/';
        out += step.tag;
        if (step.name && !step.name->empty()) out += "[" + *step.name + "]";
        if (step.index > 0) out += "#" + std::to_string(step.index + 1);
    }
    return out;
}

}  // namespace sinew::io
