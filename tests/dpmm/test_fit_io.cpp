#include "garrt/dpmm/fit_io.hpp"

#include <gtest/gtest.h>

#include "garrt/io/sha256.hpp"

namespace {

garrt::io::PoseTable table() {
  return garrt::io::parse_pose_csv(
      "x,y,z,qw,qx,qy,qz,quality,type\n"
      "0,0,0,1,0,0,0,0.9,handle\n"
      "1,0,0,1,0,0,0,0.5,body\n"
      "2,0,0,0,1,0,0,0.75,body\n",
      "t.csv");
}

TEST(FitIo, SelectsRowsByQuality) {
  const auto t = table();
  EXPECT_EQ(garrt::dpmm::select_rows(t, std::nullopt, "t.csv").size(), 3u);
  EXPECT_EQ(garrt::dpmm::select_rows(t, 0.7, "t.csv"), (std::vector<std::size_t>{0, 2}));
  try {
    garrt::dpmm::select_rows(t, 0.95, "t.csv");
    ADD_FAILURE();
  } catch (const garrt::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv: no pose has quality >= 0.95"), std::string::npos) << e.what();
  }
  const auto nq = garrt::io::parse_pose_csv("x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n", "n.csv");
  EXPECT_THROW(garrt::dpmm::select_rows(nq, 0.5, "n.csv"), garrt::ParseError);
  const auto empty = garrt::io::parse_pose_csv("x,y,z,qw,qx,qy,qz\n", "e.csv");
  EXPECT_THROW(garrt::dpmm::select_rows(empty, std::nullopt, "e.csv"), garrt::ParseError);
}

TEST(FitIo, MembershipSumsToOne) {
  using garrt::density::Component;
  const garrt::density::Mixture m({Component(1, Eigen::Vector3d(0, 0, 0), Eigen::Matrix3d::Identity(), Eigen::Vector4d(1, 0, 0, 0), 50),
                                   Component(1, Eigen::Vector3d(2, 0, 0), Eigen::Matrix3d::Identity(), Eigen::Vector4d(0, 1, 0, 0), 50)});
  const auto p = garrt::dpmm::membership(m, {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector4d(1, 0, 0, 0)});
  EXPECT_NEAR(p[0] + p[1], 1.0, 1e-15);
  EXPECT_GT(p[0], 0.999);
}

TEST(Sha256, KnownDigests) {
  EXPECT_EQ(garrt::io::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(garrt::io::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(garrt::io::sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

}  // namespace

// The unmet checks of a record's diagnostics, with their values; a record whose checks all pass
// (the final window differs from the rule's under --burn-in) said "too few draws to check".
TEST(FitIo, UnmetChecksNameTheFailingChecksOrWhyNoneFails) {
  using garrt::dpmm::unmet_checks;
  nlohmann::json d = {{"rhat", {{"k", 1.5}, {"log_posterior", 1.001}, {"alpha", 1.02}}},
                      {"ess", {{"k", 40.0}, {"log_posterior", 300.0}, {"alpha", 120.0}}}};
  EXPECT_EQ(unmet_checks(d, 1.01, 100), "split R-hat of K 1.500, of alpha 1.020 (need < 1.01); bulk ESS of K 40 (need >= 100)");
  d["rhat"] = {{"k", 1.0}, {"log_posterior", 1.0}, {"alpha", 1.0}};
  d["ess"] = {{"k", 400.0}, {"log_posterior", 400.0}, {"alpha", 400.0}};
  EXPECT_NE(unmet_checks(d, 1.01, 100).find("the final diagnostics (over the draws after the burn-in) pass"),
            std::string::npos);
  EXPECT_EQ(unmet_checks(nlohmann::json{{"rhat", nlohmann::json::object()}, {"ess", nlohmann::json::object()}}, 1.01, 100),
            "too few draws to check");
}
