#include "scene/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace rvx {
namespace {

// advise_huge_pages is a hint to the kernel: what can be asserted is that it changes nothing a
// program sees (contents, sizes, capacities), for small, large and unaligned buffers.
TEST(HugePages, AdvisedVectorHoldsItsFillAndSize) {
  for (const std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(1000), std::size_t(3) << 20, (std::size_t(5) << 20) + 7}) {
    const std::vector<std::int16_t> v = advised_vector<std::int16_t>(n, std::int16_t(-1024));
    ASSERT_EQ(v.size(), n);
    EXPECT_GE(v.capacity(), n);
    std::size_t wrong = 0;
    for (const std::int16_t x : v) wrong += x != -1024 ? 1 : 0;
    EXPECT_EQ(wrong, 0u) << n;
  }
}

TEST(HugePages, ReserveAdvisedReservesWithoutFilling) {
  std::vector<float> v;
  reserve_advised(v, std::size_t(3) << 20);
  EXPECT_TRUE(v.empty());
  EXPECT_GE(v.capacity(), std::size_t(3) << 20);
  v.resize(std::size_t(3) << 20, 2.5f);
  EXPECT_EQ(v.front(), 2.5f);
  EXPECT_EQ(v.back(), 2.5f);
}

TEST(HugePages, AdviceOnOddRangesIsHarmless) {
  advise_huge_pages(nullptr, std::size_t(64) << 20);
  std::vector<std::uint8_t> bytes(std::size_t(9) << 20, 7);
  advise_huge_pages(bytes.data() + 3, bytes.size() - 5);  // unaligned, already written
  advise_huge_pages(bytes.data(), 100);                   // below the threshold
  std::size_t wrong = 0;
  for (const std::uint8_t b : bytes) wrong += b != 7 ? 1 : 0;
  EXPECT_EQ(wrong, 0u);
}

}  // namespace
}  // namespace rvx
