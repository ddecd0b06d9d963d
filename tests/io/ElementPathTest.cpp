// Element paths: taken in one Document, they name the same element in a copy of it (the undo
// stack's snapshots), follow a named element past edits of its siblings, and resolve to
// nothing once the element is gone.
#include <gtest/gtest.h>

#include <string>

#include "sinew/io/Document.h"
#include "sinew/io/ElementPath.h"

using namespace sinew::io;
using tinyxml2::XMLElement;

namespace {

const char* const kXml = R"(<?xml version="1.0"?>
<NeuromechanicFile>
  <Bodies>
    <RigidBody Name="base"><Mass>1</Mass></RigidBody>
    <RigidBody Name="link1"><Mass>2</Mass></RigidBody>
    <RigidBody Name="link2"><Mass>3</Mass></RigidBody>
  </Bodies>
  <Muscles>
    <Muscle Name="m1"><Model Type="Zajac"><MusclePath>
      <Point Parent="base">0 0 0</Point>
      <Point Parent="link1">0 1 0</Point>
      <Point Parent="link2">0 2 0</Point>
    </MusclePath></Model></Muscle>
  </Muscles>
  <Neurons>
    <Neuron Name="n1"><Synapse Name="s" Type="constant">0.1 0</Synapse><Synapse Name="s" Type="constant">0.2 0</Synapse></Neuron>
  </Neurons>
</NeuromechanicFile>
)";

void load(Document& d) {
    LoadError e;
    ASSERT_TRUE(d.loadString(kXml, "paths.nmcb", &e)) << e.message;
}

XMLElement* body(Document& d, const char* name) {
    for (auto* b : children(firstChild(d.root(), "Bodies"), "RigidBody"))
        if (nameOf(b) == name) return b;
    return nullptr;
}

std::vector<XMLElement*> points(Document& d) {
    auto* path = firstChild(
        firstChild(firstChild(firstChild(d.root(), "Muscles"), "Muscle"), "Model"), "MusclePath");
    return children(path, "Point");
}

}  // namespace

TEST(ElementPath, ResolvesToTheSameElementInACopy) {
    Document d;
    load(d);
    const XMLElement* mass = firstChild(body(d, "link1"), "Mass");
    const XMLElement* third = points(d)[2];
    const ElementPath massPath = ElementPath::of(mass), thirdPath = ElementPath::of(third);
    EXPECT_EQ(massPath.toString(), "NeuromechanicFile/Bodies/RigidBody[link1]/Mass");
    EXPECT_EQ(thirdPath.toString(),
              "NeuromechanicFile/Muscles/Muscle[m1]/Model/MusclePath/Point#3");
    EXPECT_EQ(massPath.resolve(d), mass);
    EXPECT_EQ(thirdPath.resolve(d), third);

    Document copy;
    copy.copyFrom(d);
    XMLElement* inCopy = massPath.resolve(copy);
    ASSERT_NE(inCopy, nullptr);
    EXPECT_NE(inCopy, mass);                  // another tree...
    EXPECT_EQ(pathOf(inCopy), pathOf(mass));  // ...the same place
    EXPECT_EQ(textOf(inCopy), "2");
    EXPECT_EQ(ElementPath::of(inCopy), massPath);
    ASSERT_NE(thirdPath.resolve(copy), nullptr);
    EXPECT_EQ(std::string(attribute(thirdPath.resolve(copy), "Parent")), "link2");
    // Siblings with the same tag and Name are told apart by their place.
    auto synapses = children(firstChild(firstChild(d.root(), "Neurons"), "Neuron"), "Synapse");
    const ElementPath second = ElementPath::of(synapses[1]);
    EXPECT_EQ(textOf(second.resolve(copy)), "0.2 0");
}

TEST(ElementPath, FollowsANamedElementPastItsSiblingsAndLosesARemovedOne) {
    Document d;
    load(d);
    const ElementPath link2 = ElementPath::of(firstChild(body(d, "link2"), "Mass"));
    const ElementPath link1 = ElementPath::of(body(d, "link1"));
    // A sibling before it removed: a named element keeps its path.
    XMLElement* base = body(d, "base");
    base->Parent()->DeleteChild(base);
    ASSERT_NE(link2.resolve(d), nullptr);
    EXPECT_EQ(textOf(link2.resolve(d)), "3");
    // The element itself removed: nothing, even though another RigidBody is in its place.
    XMLElement* l1 = body(d, "link1");
    l1->Parent()->DeleteChild(l1);
    EXPECT_EQ(link1.resolve(d), nullptr);
    // Renamed: the old path names nothing.
    body(d, "link2")->SetAttribute("Name", "forearm");
    EXPECT_EQ(link2.resolve(d), nullptr);
}

TEST(ElementPath, AnUnnamedRepeatIsKnownByItsPlace) {
    Document d;
    load(d);
    const ElementPath second = ElementPath::of(points(d)[1]);
    const ElementPath third = ElementPath::of(points(d)[2]);
    XMLElement* first = points(d)[0];
    first->Parent()->DeleteChild(first);
    // Two points left: the second place holds what was third, the third is gone.
    ASSERT_NE(second.resolve(d), nullptr);
    EXPECT_EQ(std::string(attribute(second.resolve(d), "Parent")), "link2");
    EXPECT_EQ(third.resolve(d), nullptr);
}

TEST(ElementPath, EmptyAndDetachedPathsResolveToNothing) {
    Document d;
    load(d);
    EXPECT_TRUE(ElementPath().empty());
    EXPECT_EQ(ElementPath().resolve(d), nullptr);
    EXPECT_TRUE(ElementPath::of(nullptr).empty());
    XMLElement* loose = d.xml().NewElement("Mass");  // in no tree yet
    EXPECT_TRUE(ElementPath::of(loose).empty());
    d.xml().DeleteNode(loose);
    // The root's path resolves to the root, in an empty Document to nothing.
    const ElementPath root = ElementPath::of(d.root());
    EXPECT_EQ(root.toString(), "NeuromechanicFile");
    EXPECT_EQ(root.resolve(d), d.root());
    Document empty;
    EXPECT_EQ(root.resolve(empty), nullptr);
    const Document& constant = d;
    EXPECT_EQ(root.resolve(constant), d.root());
}
