// SmallPodVector: the inline-then-heap vector of the exact engine's polynomials.
#include "plans/small_pod_vector.h"

#include <gtest/gtest.h>

#include <numeric>
#include <utility>
#include <vector>

namespace selfassess::internal {
namespace {

using Small = SmallPodVector<int, 4>;

std::vector<int> Contents(const Small& v) { return {v.begin(), v.end()}; }

Small Iota(int n) {
  Small v;
  for (int i = 0; i < n; ++i) v.push_back(i);
  return v;
}

TEST(SmallPodVector, GrowsFromInlineToHeapKeepingTheElements) {
  Small v;
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.capacity(), 4u);
  for (int i = 0; i < 100; ++i) v.push_back(i * i);
  ASSERT_EQ(v.size(), 100u);
  EXPECT_GE(v.capacity(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(v[i], i * i);
  EXPECT_EQ(v.front(), 0);
  EXPECT_EQ(v.back(), 99 * 99);
}

TEST(SmallPodVector, PushBackOfItsOwnElementWhileGrowing) {
  // The element is read before the storage it lives in is replaced.
  Small v = Iota(4);  // full inline
  v.push_back(v[2]);
  EXPECT_EQ(Contents(v), (std::vector<int>{0, 1, 2, 3, 2}));
  Small w = Iota(8);  // full on the heap
  w.push_back(w[7]);
  EXPECT_EQ(w.back(), 7);
}

TEST(SmallPodVector, CopiesAreIndependent) {
  for (int n : {0, 3, 4, 9}) {  // empty, inline, full inline, heap
    Small original = Iota(n);
    Small copy(original);
    EXPECT_EQ(copy, original) << n;
    copy.push_back(42);
    EXPECT_EQ(original.size(), static_cast<std::size_t>(n));
    Small assigned;
    assigned = original;
    EXPECT_EQ(Contents(assigned), Contents(original)) << n;
    assigned = assigned;  // self-assignment keeps the elements
    EXPECT_EQ(Contents(assigned), Contents(original)) << n;
  }
}

TEST(SmallPodVector, MovesTakeTheElementsAndLeaveTheSourceEmpty) {
  for (int n : {0, 3, 4, 9}) {
    Small source = Iota(n);
    const std::vector<int> expected = Contents(source);
    Small moved(std::move(source));
    EXPECT_EQ(Contents(moved), expected) << n;
    EXPECT_TRUE(source.empty());  // NOLINT(bugprone-use-after-move): specified here
    EXPECT_EQ(source.capacity(), 4u);
    source.push_back(7);  // still usable
    EXPECT_EQ(Contents(source), std::vector<int>{7});
    Small target = Iota(6);  // a heap block to release
    target = std::move(moved);
    EXPECT_EQ(Contents(target), expected) << n;
  }
}

TEST(SmallPodVector, InsertEraseAssignResize) {
  Small v = Iota(3);
  const int more[] = {10, 11, 12, 13};
  v.insert(v.begin() + 1, std::begin(more), std::end(more));
  EXPECT_EQ(Contents(v), (std::vector<int>{0, 10, 11, 12, 13, 1, 2}));
  v.insert(v.end(), std::begin(more), std::begin(more) + 1);
  EXPECT_EQ(v.back(), 10);
  v.erase(v.begin() + 1, v.begin() + 5);
  EXPECT_EQ(Contents(v), (std::vector<int>{0, 1, 2, 10}));
  v.assign(6, 5);
  EXPECT_EQ(Contents(v), std::vector<int>(6, 5));
  v.assign(std::begin(more), std::end(more));
  EXPECT_EQ(Contents(v), (std::vector<int>{10, 11, 12, 13}));
  v.resize(2);
  v.resize(5);  // the new elements are value-initialised
  EXPECT_EQ(Contents(v), (std::vector<int>{10, 11, 0, 0, 0}));
  v.clear();
  EXPECT_TRUE(v.empty());
  const Small listed = {4, 5, 6};
  EXPECT_EQ(Contents(listed), (std::vector<int>{4, 5, 6}));
  EXPECT_FALSE(listed == Iota(3));
}

}  // namespace
}  // namespace selfassess::internal
