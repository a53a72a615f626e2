// Shapes: tessellation is closed and outward, volumes match closed forms, validation.

#include "garrt/constants.hpp"
#include "garrt/shape/shape.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "garrt/error.hpp"

namespace garrt::shape {
namespace {


double ngon_area_factor(int n) { return 0.5 * n * std::sin(2.0 * kPi / n); }

TEST(Shape, BoxMeshIsExact) {
  const Box b{Eigen::Vector3d(0.1, 0.2, 0.3)};
  const TriangleMesh m = tessellate(b);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.volume(), 0.006, 1e-17);
  EXPECT_DOUBLE_EQ(volume(b), 0.1 * 0.2 * 0.3);
  EXPECT_TRUE(m.bounds().min().isApprox(Eigen::Vector3d(-0.05, -0.1, -0.15)));
  EXPECT_NEAR(bounding_radius(b), 0.5 * std::sqrt(0.01 + 0.04 + 0.09), 1e-16);
}

TEST(Shape, CylinderMeshIsARegularPrism) {
  for (int n : {3, 8, 32, 100}) {
    const Cylinder c{0.05, 0.3};
    const TriangleMesh m = tessellate(c, n);
    EXPECT_TRUE(m.is_closed()) << n;
    EXPECT_NEAR(m.volume(), ngon_area_factor(n) * 0.05 * 0.05 * 0.3, 1e-17) << n;
  }
  EXPECT_NEAR(volume(Cylinder{0.05, 0.3}), kPi * 0.0025 * 0.3, 1e-17);
}

TEST(Shape, SphereMeshIsAStackOfFrusta) {
  const double r = 0.2;
  for (int n : {8, 32, 64}) {
    const TriangleMesh m = tessellate(Sphere{r}, n);
    EXPECT_TRUE(m.is_closed()) << n;
    // Exact polyhedron volume: frusta between latitude rings of regular n-gons.
    const int rings = n / 2;
    double v = 0.0;
    for (int k = 0; k < rings; ++k) {
      const double a0 = kPi * k / rings, a1 = kPi * (k + 1) / rings;
      const double z0 = -r * std::cos(a0), z1 = -r * std::cos(a1);
      const double p0 = r * std::sin(a0), p1 = r * std::sin(a1);
      v += (z1 - z0) * ngon_area_factor(n) * (p0 * p0 + p0 * p1 + p1 * p1) / 3.0;
    }
    EXPECT_NEAR(m.volume(), v, 1e-15) << n;
  }
  EXPECT_NEAR(tessellate(Sphere{r}, 64).volume() / volume(Sphere{r}), 1.0, 5e-3);
}

TEST(Shape, AppendTransformsAndReindexes) {
  TriangleMesh m = tessellate(Box{Eigen::Vector3d::Ones()});
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(5, 0, 0);
  m.append(tessellate(Box{Eigen::Vector3d::Ones()}), t);
  EXPECT_EQ(m.vertices.size(), 16u);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.volume(), 2.0, 1e-14);
  EXPECT_NEAR(m.bounds().max().x(), 5.5, 1e-15);
}

TEST(Shape, OpenMeshIsNotClosed) {
  TriangleMesh m = tessellate(Box{Eigen::Vector3d::Ones()});
  m.triangles.pop_back();
  EXPECT_FALSE(m.is_closed());
  TriangleMesh flipped = tessellate(Box{Eigen::Vector3d::Ones()});
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_FALSE(flipped.is_closed());
}

TEST(Shape, ValidationAndDescription) {
  EXPECT_EQ(validate(Box{Eigen::Vector3d(1, 1, 1)}), "");
  EXPECT_NE(validate(Box{Eigen::Vector3d(1, 0, 1)}), "");
  EXPECT_NE(validate(Cylinder{-1, 1}), "");
  EXPECT_NE(validate(Sphere{std::nan("")}), "");
  EXPECT_NE(validate(TriangleMesh{}), "");
  TriangleMesh bad = tessellate(Box{Eigen::Vector3d::Ones()});
  bad.triangles[0][0] = 99;
  EXPECT_NE(validate(bad), "");
  EXPECT_EQ(describe(Box{Eigen::Vector3d(0.05, 0.1, 0.2)}), "box 0.05 x 0.1 x 0.2");
  EXPECT_EQ(describe(Cylinder{0.03, 0.3}), "cylinder r 0.03 l 0.3");
  EXPECT_EQ(describe(Sphere{0.1}), "sphere r 0.1");
  EXPECT_THROW(tessellate(Cylinder{1, 1}, 2), InvalidArgument);
}

}  // namespace
}  // namespace garrt::shape
