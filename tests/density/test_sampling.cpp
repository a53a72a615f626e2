#include "garrt/density/sampling.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "garrt/density/density_json.hpp"

namespace {

garrt::density::Mixture validation() {
  return garrt::density::read_density(std::string(GARRT_DATA_DIR) + "/synthetic/validation.json").mixture;
}

TEST(Sampling, SameSeedSameSamplesWhateverTheThreads) {
  const auto m = validation();
  garrt::density::SampleOptions o;
  o.count = 10000;  // three blocks of 4096
  o.seed = 5;
  o.threads = 1;
  const auto a = garrt::density::sample_poses(m, o);
  o.threads = 3;
  const auto b = garrt::density::sample_poses(m, o);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i].pose.position, b.samples[i].pose.position);
    ASSERT_EQ(a.samples[i].pose.orientation, b.samples[i].pose.orientation);
    ASSERT_EQ(a.samples[i].component, b.samples[i].component);
  }
  EXPECT_EQ(a.proposals, 10000u);
  o.seed = 6;
  const auto c = garrt::density::sample_poses(m, o);
  EXPECT_NE(a.samples[0].pose.position, c.samples[0].pose.position);
}

TEST(Sampling, TruncationCountsProposals) {
  const auto m = validation();
  garrt::density::SampleOptions o;
  o.count = 5000;
  o.truncate = true;
  const auto r = garrt::density::sample_poses(m, o);
  EXPECT_GT(r.proposals, r.samples.size());
  const garrt::density::TruncatedSampler t(m);
  for (const auto& s : r.samples) ASSERT_TRUE(t.accepts(s.component, s.pose));
}

TEST(Sampling, CsvHasTheDocumentedColumns) {
  const auto m = validation();
  garrt::density::SampleOptions o;
  o.count = 3;
  const auto r = garrt::density::sample_poses(m, o);
  std::ostringstream os;
  garrt::density::write_samples_csv(os, r.samples);
  const std::string text = os.str();
  EXPECT_EQ(text.substr(0, text.find('\n')), "x,y,z,qw,qx,qy,qz,component");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);
  EXPECT_EQ(garrt::io::parse_double(text.substr(text.find('\n') + 1, text.find(',', text.find('\n')) - text.find('\n') - 1), "t", 2, "x"),
            r.samples[0].pose.position[0]);  // shortest round-trip text reads back exactly
}

TEST(Sampling, ZeroSamplesAndBadThreads) {
  const auto m = validation();
  garrt::density::SampleOptions o;
  o.count = 0;
  EXPECT_TRUE(garrt::density::sample_poses(m, o).samples.empty());
  o.threads = 0;
  EXPECT_THROW(garrt::density::sample_poses(m, o), garrt::InvalidArgument);
}

// The truncation settings are checked only when truncating (sigma = 0 refused a plain draw).
TEST(Sampling, TruncationSettingsAreCheckedOnlyWhenTruncating) {
  const auto m = validation();
  garrt::density::SampleOptions o;
  o.count = 10;
  o.sigma = 0.0;
  o.orientation_mass = 1.5;
  EXPECT_EQ(garrt::density::sample_poses(m, o).samples.size(), 10u);
  o.truncate = true;
  EXPECT_THROW(garrt::density::sample_poses(m, o), garrt::InvalidArgument);
  o.sigma = 3.0;
  EXPECT_THROW(garrt::density::sample_poses(m, o), garrt::InvalidArgument);
  o.orientation_mass = 0.9;
  EXPECT_EQ(garrt::density::sample_poses(m, o).samples.size(), 10u);
}

}  // namespace
