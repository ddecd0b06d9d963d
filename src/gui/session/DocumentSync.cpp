#include "DocumentSync.h"

#include <cstring>

namespace sinew::gui {
namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

bool same(const char* a, const char* b) { return std::strcmp(a ? a : "", b ? b : "") == 0; }

// Same kind of node, and for elements the same tag: such a pair is synced in place.
bool matches(const XMLNode* a, const XMLNode* b) {
    if (a->ToElement() && b->ToElement()) return same(a->Value(), b->Value());
    if (a->ToText() && b->ToText()) return a->ToText()->CData() == b->ToText()->CData();
    if (a->ToComment() && b->ToComment()) return true;
    if (a->ToDeclaration() && b->ToDeclaration()) return true;
    if (a->ToUnknown() && b->ToUnknown()) return true;
    return false;
}

bool sameAttributes(const XMLElement* a, const XMLElement* b) {
    const XMLAttribute* x = a->FirstAttribute();
    const XMLAttribute* y = b->FirstAttribute();
    for (; x && y; x = x->Next(), y = y->Next())
        if (!same(x->Name(), y->Name()) || !same(x->Value(), y->Value())) return false;
    return !x && !y;
}

void copyAttributes(XMLElement* live, const XMLElement* target) {
    while (const XMLAttribute* a = live->FirstAttribute()) live->DeleteAttribute(a->Name());
    for (const XMLAttribute* a = target->FirstAttribute(); a; a = a->Next())
        live->SetAttribute(a->Name(), a->Value());
}

}  // namespace

bool syncTree(XMLNode* live, const XMLNode* target) {
    bool structural = false;
    if (auto* e = live->ToElement()) {
        if (!sameAttributes(e, target->ToElement())) copyAttributes(e, target->ToElement());
    } else if (!live->ToDocument() && !same(live->Value(), target->Value())) {
        live->SetValue(target->Value());
    }
    XMLNode* l = live->FirstChild();
    const XMLNode* t = target->FirstChild();
    while (t) {
        if (l && matches(l, t)) {
            structural = syncTree(l, t) || structural;
            l = l->NextSibling();
        } else {
            XMLNode* clone = t->DeepClone(live->GetDocument());
            if (l) {
                XMLNode* next = l->NextSibling();
                if (l->ToElement() || clone->ToElement()) structural = true;
                live->InsertAfterChild(l, clone);
                live->DeleteChild(l);
                l = next;
            } else {
                if (clone->ToElement()) structural = true;
                live->InsertEndChild(clone);
            }
        }
        t = t->NextSibling();
    }
    while (l) {
        XMLNode* next = l->NextSibling();
        if (l->ToElement()) structural = true;
        live->DeleteChild(l);
        l = next;
    }
    return structural;
}

}  // namespace sinew::gui
