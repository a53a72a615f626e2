#pragma once
/// @file
/// A fixed-capacity list of 6-joint inverse-kinematics solutions, so that solving never touches
/// the heap.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "garrt/error.hpp"

namespace garrt::robot {

/// Joint values of a 6-axis arm (radians for revolute joints).
using Joints6 = Eigen::Matrix<double, 6, 1>;

/// Up to kCapacity solutions stored inline. An OPW arm has at most 8 solutions up to joint
/// periodicity; each joint whose range exceeds 2π multiplies that (the UP6's T axis, ±350°,
/// doubles it: at most 16). When more would be produced, the extra ones are dropped and
/// truncated() reports it; OpwKinematics::solve() then lists one solution of every branch first, so
/// only periodic copies are dropped.
class IkSolutions {
 public:
  static constexpr std::size_t kCapacity = 64;

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool truncated() const { return truncated_; }
  const Joints6& operator[](std::size_t i) const {
    GARRT_ASSERT(i < size_);
    return items_[i];
  }
  const Joints6* begin() const { return items_.data(); }
  const Joints6* end() const { return items_.data() + size_; }

  void clear() {
    size_ = 0;
    truncated_ = false;
  }
  /// Appends q, or marks the list truncated when full.
  void push_back(const Joints6& q) {
    if (size_ < kCapacity) {
      items_[size_++] = q;
    } else {
      truncated_ = true;
    }
  }
  /// Marks the list truncated (solutions were dropped before they reached it).
  void mark_truncated() { truncated_ = true; }
  /// The solutions as a vector (allocates).
  std::vector<Joints6> to_vector() const { return std::vector<Joints6>(begin(), end()); }

 private:
  std::array<Joints6, kCapacity> items_;
  std::size_t size_ = 0;
  bool truncated_ = false;
};

}  // namespace garrt::robot
