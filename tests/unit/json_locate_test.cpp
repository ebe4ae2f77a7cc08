// SPDX-License-Identifier: MIT
//
// Tests of the scene loader's text locator (scene/json_locate.h), which places its errors:
// JSON paths as written in messages, values, keys and the last duplicate key found in the
// text, columns counted in code points, and nesting beyond a depth.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "scene/json_locate.h"

namespace irt {
namespace {

TEST(JsonLocate, PathsAreWrittenAsInTheBrief) {
    JsonPath p = JsonPath().key("objects").index(12).key("children").index(0).key("radius");
    EXPECT_EQ(p.str(), "objects[12].children[0].radius");
    EXPECT_EQ(JsonPath().key("materials").key("red").key("diffuse").str(), "materials.red.diffuse");
    EXPECT_EQ(JsonPath().key("materials").key("a.b").key("ior").str(), "materials[\"a.b\"].ior");
    EXPECT_EQ(JsonPath().str(), "");
}

TEST(JsonLocate, FindsValuesKeysAndTheLastDuplicate) {
    std::string text =
        "\xEF\xBB\xBF{\"a\\u0062\": [1, {\"x\": 2, \"y\": [3, 4]}],\n \"c\": 5, \"c\": 6}";
    auto loc = locateJsonPath(text, JsonPath().key("ab").index(1).key("y").index(1));
    ASSERT_TRUE(loc);
    EXPECT_EQ(loc->stepsFound, 4u);
    EXPECT_EQ(text[loc->valueOffset], '4');
    loc = locateJsonPath(text, JsonPath().key("c"));
    ASSERT_TRUE(loc);
    EXPECT_EQ(text[loc->valueOffset], '6');
    EXPECT_EQ(lineColumnAt(text, *loc->keyOffset).line, 2);
    EXPECT_EQ(lineColumnAt(text, *loc->keyOffset).column, 10);
    // A missing tail: the deepest existing prefix.
    loc = locateJsonPath(text, JsonPath().key("ab").index(7));
    ASSERT_TRUE(loc);
    EXPECT_EQ(loc->stepsFound, 1u);
    EXPECT_EQ(text[loc->valueOffset], '[');

    auto dup = findDuplicateKey(text);
    ASSERT_TRUE(dup);
    EXPECT_EQ(dup->path.str(), "c");
    EXPECT_EQ(text.substr(dup->keyOffset, 3), "\"c\"");
    EXPECT_GT(dup->keyOffset, text.find("\"c\""));
    EXPECT_FALSE(findDuplicateKey("{\"a\": {\"a\": 1}, \"b\": [{\"a\": 1}, {\"a\": 2}]}"));
    auto nested = findDuplicateKey("{\"l\": [{}, [], {\"k\": 1, \"k\\u0000\": 2, \"k\": 3}]}");
    ASSERT_TRUE(nested);
    EXPECT_EQ(nested->path.str(), "l[2].k");
}

TEST(JsonLocate, CountsCodePointsInColumns) {
    std::string text = "{\"caf\xC3\xA9\": 1}";
    EXPECT_EQ(lineColumnAt(text, text.find('1')).column, 10);
    EXPECT_EQ(lineColumnAt(text, 0).line, 1);
    EXPECT_EQ(lineColumnAt("a\nb", 99).line, 2);  // clamped to the end
}

TEST(JsonLocate, NestingBeyond) {
    EXPECT_EQ(findNestingBeyond("[[\"[[[\"]]", 2), std::nullopt);
    EXPECT_EQ(findNestingBeyond("[{\"a\": [1]}]", 2), std::optional<std::size_t>(7));
}

}  // namespace
}  // namespace irt
