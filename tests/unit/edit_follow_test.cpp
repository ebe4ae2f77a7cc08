// SPDX-License-Identifier: MIT
//
// followObjects: where each object of the tree goes through an edit, its undo and its
// redo, checked against the objects' names after the edit, for the tree edits the studio
// makes (add, duplicate, delete, move) and for random runs of them.
#include <gtest/gtest.h>

#include <random>

#include "edit/object_follow.h"
#include "edit/scene_document.h"
#include "edit/scene_edits.h"
#include "util/error.h"

namespace irt {
namespace {

const char* kScene = R"({
  "format": "irt-scene", "version": 1,
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 45},
  "materials": {"m": {}},
  "objects": [
    {"name": "g", "type": "group", "material": "m", "children": [
      {"name": "a", "type": "sphere", "center": [0, 0, 0], "radius": 1},
      {"name": "b", "type": "box", "min": [0, 0, 0], "max": [1, 1, 1]}
    ]},
    {"name": "c", "type": "sphere", "material": "m", "center": [3, 0, 0], "radius": 1},
    {"name": "h", "type": "group", "material": "m", "children": [
      {"name": "d", "type": "sphere", "center": [0, 2, 0], "radius": 1}
    ]}
  ]
})";

/// Every object's path by its name (the scenes here name every object once).
std::map<std::string, ObjectPath> pathsByName(const SceneDescription& scene) {
    std::map<std::string, ObjectPath> out;
    ObjectPath path;
    auto visit = [&](auto&& self, const std::vector<ObjectDesc>& objects) -> void {
        for (std::size_t i = 0; i < objects.size(); ++i) {
            path.push_back(int(i));
            out[objects[i].name] = path;
            self(self, objects[i].children);
            path.pop_back();
        }
    };
    visit(visit, scene.objects);
    return out;
}

/// Checks `follow` of an edit from `before` to `after`: each object kept is where its name
/// now is, each removed one is gone, and the added ones are exactly the new names' roots.
void expectFollows(const SceneDescription& before, const SceneDescription& after,
                   const ObjectFollow& follow) {
    const auto was = pathsByName(before), now = pathsByName(after);
    for (const auto& [name, path] : was) {
        auto it = follow.after.find(path);
        ASSERT_NE(it, follow.after.end()) << name;
        if (now.count(name))
            EXPECT_EQ(it->second, now.at(name)) << name;
        else
            EXPECT_FALSE(it->second) << name;
    }
    std::set<ObjectPath> added(follow.added.begin(), follow.added.end());
    for (const auto& [name, path] : now) {
        if (was.count(name))
            continue;
        // A new object is added, or lies inside one that is.
        bool inside = false;
        for (ObjectPath p = path; !p.empty() && !inside; p.pop_back()) inside = added.count(p) > 0;
        EXPECT_TRUE(inside) << name;
    }
    for (const ObjectPath& p : follow.added) {
        const ObjectDesc* o = findObject(after, p);
        ASSERT_TRUE(o);
        EXPECT_FALSE(was.count(o->name)) << o->name;
    }
}

/// Applies `patch`, checking the follow of the edit and of its undo.
void applyAndCheck(SceneDocument& doc, const Json& patch) {
    const SceneDescription before = doc.description();
    auto forward = followObjects(shapeOf(before.objects), patch);
    doc.apply(patch);
    const SceneDescription after = doc.description();
    ASSERT_TRUE(forward) << patch.dump();
    EXPECT_EQ(movesObjects(patch), !patch.empty());  // a move to where it is: no operation
    expectFollows(before, after, *forward);
    expectFollows(after, before, inverted(*forward));
}

TEST(FollowObjects, AMoveIntoAGroupTakesTheObjectNotItsOldPlace) {
    // The UX review's case: the selection sat on objects[0].children[0] ("a"); once "a"
    // moved into "h", that path is "b"'s.
    SceneDocument doc = SceneDocument::parse(kScene, "scene.json");
    const Json move = moveObjectPatch(doc.json(), {0, 0}, {2}, -1);
    auto follow = followObjects(shapeOf(doc.description().objects), move);
    ASSERT_TRUE(follow);
    EXPECT_EQ(follow->after.at({0, 0}), (ObjectPath{2, 1}));
    EXPECT_EQ(follow->after.at({0, 1}), (ObjectPath{0, 0}));
    EXPECT_TRUE(follow->added.empty());
    EXPECT_EQ(inverted(*follow).after.at({2, 1}), (ObjectPath{0, 0}));
}

TEST(FollowObjects, AddDuplicateAndDeleteShiftTheObjectsAfter) {
    SceneDocument doc = SceneDocument::parse(kScene, "scene.json");
    applyAndCheck(doc, duplicateObjectPatch(doc, {0}));  // g_copy at 1, with a and b copies
    applyAndCheck(doc, deleteObjectPatch(doc, {0, 0}));
    applyAndCheck(doc, addObjectPatch(doc.json(), {},
                                      {{"name", "e"},
                                       {"type", "sphere"},
                                       {"material", "m"},
                                       {"center", {0, 0, 0}},
                                       {"radius", 1}}));
    applyAndCheck(doc, moveObjectPatch(doc.json(), {3}, {0}, 0));
}

TEST(FollowObjects, EditsBesideTheTreeMoveNothing) {
    SceneDocument doc = SceneDocument::parse(kScene, "scene.json");
    const Json patch =
        Json::array({{{"op", "replace"}, {"path", "/objects/1/radius"}, {"value", 2.0}},
                     {{"op", "add"}, {"path", "/materials/n"}, {"value", Json::object()}}});
    EXPECT_FALSE(movesObjects(patch));
    auto follow = followObjects(shapeOf(doc.description().objects), patch);
    ASSERT_TRUE(follow);
    for (const auto& [from, to] : follow->after) EXPECT_EQ(to, from);
    EXPECT_TRUE(follow->added.empty());
}

TEST(FollowObjects, APatchMadeForAnotherTreeIsRefused) {
    SceneDocument doc = SceneDocument::parse(kScene, "scene.json");
    const auto shape = shapeOf(doc.description().objects);
    EXPECT_FALSE(followObjects(shape, Json::array({{{"op", "remove"}, {"path", "/objects/7"}}})));
    EXPECT_FALSE(followObjects(
        shape, Json::array({{{"op", "move"}, {"from", "/objects/0"}, {"path", "/objects/9"}}})));
    EXPECT_FALSE(followObjects(shape, Json::object()));
}

TEST(FollowObjects, RandomRunsOfTreeEdits) {
    // 400 random adds, duplicates, deletes and moves (into groups, CSG nodes and the top),
    // each checked forward, undone and redone by name.
    SceneDocument doc = SceneDocument::parse(kScene, "scene.json");
    std::mt19937 rng(7);
    int named = 0, applied = 0;
    for (int step = 0; step < 400; ++step) {
        const auto paths = pathsByName(doc.description());
        std::vector<ObjectPath> all, groups{{}};
        for (const auto& [name, p] : paths) {
            all.push_back(p);
            if (!findObject(doc.description(), p)->isPrimitive())
                groups.push_back(p);
        }
        auto pick = [&](const std::vector<ObjectPath>& v) {
            return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
        };
        Json patch;
        try {
            const int kind = all.size() < 4 ? 0 : std::uniform_int_distribution<int>(0, 3)(rng);
            const std::string name = "n" + std::to_string(named++);
            if (kind == 0) {
                const bool group = rng() % 2 == 0;
                Json object =
                    group ? Json{{"name", name}, {"type", "group"}, {"children", Json::array()}}
                          : Json{{"name", name},
                                 {"type", "sphere"},
                                 {"center", {0, 0, 0}},
                                 {"radius", 1}};
                object["material"] = "m";
                patch = addObjectPatch(doc.json(), pick(groups), object);
            } else if (kind == 1) {
                if (all.size() > 40)
                    continue;
                patch = duplicateObjectPatch(doc, pick(all));
            } else if (kind == 2) {
                patch = deleteObjectPatch(doc, pick(all));
            } else {
                const ObjectPath from = pick(all), to = pick(groups);
                if (to.size() >= from.size() && std::equal(from.begin(), from.end(), to.begin()))
                    continue;  // into itself: refused by the builder
                const int rows =
                    int(to.empty() ? doc.description().objects.size()
                                   : findObject(doc.description(), to)->children.size());
                patch = moveObjectPatch(doc.json(), from, to,
                                        std::uniform_int_distribution<int>(-1, rows)(rng));
            }
            applyAndCheck(doc, patch);
            ++applied;
        } catch (const Error&) {
            continue;  // an edit the scene refuses (a CSG node emptied, say): none applied
        }
        if (HasFatalFailure())
            return;
    }
    EXPECT_GT(applied, 250);
}

}  // namespace
}  // namespace irt
