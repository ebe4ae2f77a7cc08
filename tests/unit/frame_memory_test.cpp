// SPDX-License-Identifier: MIT
#include <cstdint>

#include <gtest/gtest.h>

#include "image/image.h"
#include "util/allocator.h"
#include "util/frame_memory.h"

namespace irt {
namespace {

class FrameMemory : public ::testing::Test {
protected:
    void SetUp() override { releaseFrameBlocks(); }
    void TearDown() override { releaseFrameBlocks(); }
};

TEST_F(FrameMemory, AFreedFrameBlockIsHandedOutAgainForTheSameSize) {
    const std::size_t bytes = 3 * kFrameBlockMin + 40;
    void* p = allocateFrameBlock(bytes);
    freeFrameBlock(p, bytes);
    EXPECT_EQ(frameBlocksKept(), bytes);
    void* q = allocateFrameBlock(bytes);
    EXPECT_EQ(q, p);
    EXPECT_EQ(frameBlocksKept(), 0u);
    freeFrameBlock(q, bytes);
}

TEST_F(FrameMemory, BlocksOfAHugePageOrMoreAreAlignedToOne) {
    // So the kernel can back them with huge pages (util/allocator.h, adviseHugePages).
    for (const std::size_t bytes : {kHugePageBytes, 5 * kHugePageBytes + 12345}) {
        void* p = allocateFrameBlock(bytes);
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % kHugePageBytes, 0u) << bytes;
        static_cast<unsigned char*>(p)[bytes - 1] = 1;  // the whole block is there
        freeFrameBlock(p, bytes);
        EXPECT_EQ(allocateFrameBlock(bytes), p);  // kept and handed out again
        freeFrameBlock(p, bytes);
    }
    // Smaller frame blocks are kept too, without the alignment.
    const std::size_t small = kFrameBlockMin + 8;
    void* q = allocateFrameBlock(small);
    freeFrameBlock(q, small);
    EXPECT_EQ(frameBlocksKept(), kHugePageBytes + 5 * kHugePageBytes + 12345 + small);
}

TEST_F(FrameMemory, ABlockOfAnotherSizeIsNotHandedOut) {
    const std::size_t bytes = 2 * kFrameBlockMin;
    void* p = allocateFrameBlock(bytes);
    freeFrameBlock(p, bytes);
    void* q = allocateFrameBlock(bytes + 16);
    EXPECT_NE(q, p);
    EXPECT_EQ(frameBlocksKept(), bytes);  // still kept for its own size
    freeFrameBlock(q, bytes + 16);
    EXPECT_EQ(frameBlocksKept(), 2 * bytes + 16);
}

TEST_F(FrameMemory, SmallBlocksAreNotKept) {
    const std::size_t bytes = kFrameBlockMin - 1;
    freeFrameBlock(allocateFrameBlock(bytes), bytes);
    EXPECT_EQ(frameBlocksKept(), 0u);
}

TEST_F(FrameMemory, TheOldestBlocksGoBackWhenTheCapIsReached) {
    const std::size_t bytes = kFrameCacheMax / 4;
    std::vector<void*> blocks;
    for (int k = 0; k < 5; ++k) blocks.push_back(allocateFrameBlock(bytes + k));
    for (int k = 0; k < 5; ++k) freeFrameBlock(blocks[size_t(k)], bytes + k);
    EXPECT_LE(frameBlocksKept(), kFrameCacheMax);
    // The first two went back to make room for the fifth; the last three are kept.
    EXPECT_EQ(frameBlocksKept(), 3 * bytes + 2 + 3 + 4);
    void* last = allocateFrameBlock(bytes + 4);
    EXPECT_EQ(last, blocks[4]);
    freeFrameBlock(last, bytes + 4);
}

TEST_F(FrameMemory, ABlockNoRequestWantsGoesBackInTime) {
    // The sizes of a window before it was resized: kept a while, not for good.
    const std::size_t before = 3 * kFrameBlockMin, after = 2 * kFrameBlockMin;
    freeFrameBlock(allocateFrameBlock(before), before);
    for (std::uint64_t k = 0; k < kFrameBlockAge; ++k)
        freeFrameBlock(allocateFrameBlock(after), after);
    EXPECT_EQ(frameBlocksKept(), before + after);  // not yet
    freeFrameBlock(allocateFrameBlock(after), after);
    EXPECT_EQ(frameBlocksKept(), after);
}

TEST_F(FrameMemory, AnImageOfTheLastSizeTakesTheLastImagesPixels) {
    const glm::vec3* first = nullptr;
    {
        Image a(1200, 900);
        a.at(3, 4) = glm::vec3(1.0f);
        first = a.pixels().data();
    }
    Image b(1200, 900);
    EXPECT_EQ(b.pixels().data(), first);
    // Value-initialised, as a fresh image is.
    EXPECT_EQ(b.at(3, 4), glm::vec3(0.0f));
}

}  // namespace
}  // namespace irt
