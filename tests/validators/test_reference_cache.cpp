#include <gtest/gtest.h>

#include <ccm/validators/reference_cache.hpp>
#include <filesystem>
#include <fstream>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

namespace fs = std::filesystem;

fs::path temp_folder(const std::string& name) {
  const fs::path folder = fs::path(CCM_BINARY_DIR) / "validators-tests" / name;
  fs::remove_all(folder);
  return folder;
}

std::vector<Pose> two_bends(const Rig& rig) {
  return {ccm::testing::bend_pose(rig, 10.0), ccm::testing::bend_pose(rig, 20.0)};
}

TEST(ReferenceCacheKey, IsStableAndChangesWithEveryInput) {
  const Rig& rig = ccm::testing::small_cylinder().rig;
  const std::vector<Pose> poses = two_bends(rig);
  const std::string key = elastic_cache_key(rig, {}, poses);
  EXPECT_EQ(key.size(), 32u);
  EXPECT_EQ(key, elastic_cache_key(rig, {}, poses));

  ElasticOptions finer;
  finer.cell_size = 0.25;
  EXPECT_NE(key, elastic_cache_key(rig, finer, poses));
  ElasticOptions stricter;
  stricter.tolerance = 1e-7;
  EXPECT_NE(key, elastic_cache_key(rig, stricter, poses));

  Rig moved = rig;
  moved.bind_mesh.positions[5].x() += 1e-12;
  EXPECT_NE(key, elastic_cache_key(moved, {}, poses));

  // A frame's result depends on the frames before it: the whole sequence is the key.
  std::vector<Pose> other_history = poses;
  other_history.front() = ccm::testing::bend_pose(rig, 15.0);
  EXPECT_NE(key, elastic_cache_key(rig, {}, other_history));
  EXPECT_NE(key, elastic_cache_key(rig, {}, std::span(poses).first(1)));
}

TEST(ReferenceCache, ReadsBackBitForBitAndMissesOnAnotherShapeOrABrokenFile) {
  const ReferenceCache cache(temp_folder("ReferenceCache.RoundTrip"));
  std::vector<ElasticFrame> frames(2);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    frames[f].iterations = 17 + static_cast<unsigned>(f);
    frames[f].residual = 1.0 / 3.0 + f;
    frames[f].inverted_tets = f;
    frames[f].converged = f == 0;
    for (int v = 0; v < 5; ++v) frames[f].positions.emplace_back(M_PI * v, 1e-300 * v, -0.1 * f);
  }
  const std::string key(32, 'a');
  EXPECT_FALSE(cache.load(key, 2, 5).has_value());
  ASSERT_EQ(cache.store(key, frames), "");
  const auto read = cache.load(key, 2, 5);
  ASSERT_TRUE(read.has_value());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ((*read)[f].iterations, frames[f].iterations);
    EXPECT_EQ((*read)[f].residual, frames[f].residual);
    EXPECT_EQ((*read)[f].inverted_tets, frames[f].inverted_tets);
    EXPECT_EQ((*read)[f].converged, frames[f].converged);
    EXPECT_EQ((*read)[f].positions, frames[f].positions);
  }
  EXPECT_FALSE(cache.load(key, 3, 5).has_value());
  EXPECT_FALSE(cache.load(key, 2, 6).has_value());
  fs::resize_file(cache.path_of(key), fs::file_size(cache.path_of(key)) - 1);
  EXPECT_FALSE(cache.load(key, 2, 5).has_value());
}

TEST(ReferenceCache, DisabledWithoutAFolder) {
  const ReferenceCache cache;
  EXPECT_FALSE(cache.enabled());
  EXPECT_EQ(cache.store("k", {ElasticFrame{}}), "");
  EXPECT_FALSE(cache.load("k", 1, 0).has_value());
}

TEST(ReferenceCache, DefaultFolderFollowsXdgCacheHome) {
  const char* old = std::getenv("XDG_CACHE_HOME");
  const std::string saved = old ? old : "";
  setenv("XDG_CACHE_HOME", "/tmp/ccm-xdg", 1);
  EXPECT_EQ(ReferenceCache::default_folder(), fs::path("/tmp/ccm-xdg/ccm-suite/reference"));
  if (old)
    setenv("XDG_CACHE_HOME", saved.c_str(), 1);
  else
    unsetenv("XDG_CACHE_HOME");
}

}  // namespace
}  // namespace ccm::validators
