// IkSolutions: the fixed-capacity list.

#include "garrt/robot/ik_solutions.hpp"

#include <gtest/gtest.h>

namespace garrt::robot {
namespace {

TEST(IkSolutions, StoresUpToCapacityThenMarksTruncated) {
  IkSolutions s;
  EXPECT_TRUE(s.empty());
  for (std::size_t i = 0; i < IkSolutions::kCapacity; ++i) s.push_back(Joints6::Constant(static_cast<double>(i)));
  EXPECT_EQ(s.size(), IkSolutions::kCapacity);
  EXPECT_FALSE(s.truncated());
  s.push_back(Joints6::Zero());
  EXPECT_EQ(s.size(), IkSolutions::kCapacity);
  EXPECT_TRUE(s.truncated());
  EXPECT_EQ(s[3][0], 3.0);
  EXPECT_EQ(s.to_vector().size(), IkSolutions::kCapacity);
  std::size_t n = 0;
  for (const auto& q : s) n += q.size() == 6;
  EXPECT_EQ(n, IkSolutions::kCapacity);
  s.clear();
  EXPECT_TRUE(s.empty());
  EXPECT_FALSE(s.truncated());
}

}  // namespace
}  // namespace garrt::robot
