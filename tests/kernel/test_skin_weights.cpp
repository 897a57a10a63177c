#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/core/skin_weights.hpp>
#include <limits>

namespace ccm {
namespace {

using ::testing::HasSubstr;
using Lists = std::vector<std::vector<Influence>>;

std::string error_of(const Lists& lists, std::size_t bones = 2) {
  try {
    SkinWeights::from_lists(lists, bones, WeightPolicy::kStrict, "weights.txt");
  } catch (const WeightError& e) {
    return e.what();
  }
  return "";
}

TEST(SkinWeights, AcceptsValidWeightsAndDropsZeros) {
  const auto w = SkinWeights::from_lists({{{0, 1.0}}, {{0, 0.25}, {1, 0.75}, {0, 0.0}}}, 2,
                                         WeightPolicy::kStrict, "t");
  ASSERT_EQ(w.vertex_count(), 2u);
  EXPECT_EQ(w.of(1).size(), 2u);
  EXPECT_EQ(w.dominant(1).bone, 1u);
}

TEST(SkinWeights, RejectsNaNNamingTheVertex) {
  const auto msg = error_of({{{0, 1.0}}, {{0, std::numeric_limits<double>::quiet_NaN()}}});
  EXPECT_THAT(msg, HasSubstr("weights.txt"));
  EXPECT_THAT(msg, HasSubstr("vertex 1"));
  EXPECT_THAT(msg, HasSubstr("not finite"));
}

TEST(SkinWeights, RejectsNegative) {
  EXPECT_THAT(error_of({{{0, 1.5}, {1, -0.5}}}), HasSubstr("vertex 0: weight -0.5"));
}

TEST(SkinWeights, RejectsSumNotOne) {
  EXPECT_THAT(error_of({{{0, 1.0}}, {{0, 1.0}}, {{0, 0.5}, {1, 0.4}}}),
              HasSubstr("vertex 2: weights sum to 0.9"));
}

TEST(SkinWeights, RejectsEmptyVertex) {
  EXPECT_THAT(error_of({{{0, 1.0}}, {}}), HasSubstr("vertex 1: no influence"));
}

TEST(SkinWeights, RejectsBoneOutOfRange) {
  EXPECT_THAT(error_of({{{5, 1.0}}}), HasSubstr("vertex 0: bone index 5 out of range"));
}

TEST(SkinWeights, NormalisesWithACountedWarningWhenAsked) {
  WarningLog log;
  const auto w = SkinWeights::from_lists({{{0, 0.5}, {1, 0.3}}, {{0, 1.0}}}, 2,
                                         WeightPolicy::kNormalise, "t", &log);
  EXPECT_EQ(log.count("weights_normalised"), 1u);
  EXPECT_NEAR(w.of(0)[0].weight + w.of(0)[1].weight, 1.0, 1e-15);
  EXPECT_NEAR(w.of(0)[0].weight, 0.625, 1e-15);
}

TEST(SkinWeights, NormalisingRejectsASumThatOverflows) {
  // Two finite weights whose sum is infinite would normalise to zero weights: LBS would send
  // the vertex to the origin and DQS would divide by a zero norm.
  WarningLog log;
  try {
    SkinWeights::from_lists({{{0, 1.0}}, {{0, 1e308}, {1, 1e308}}}, 2, WeightPolicy::kNormalise,
                            "weights.txt", &log);
    FAIL() << "expected WeightError";
  } catch (const WeightError& e) {
    EXPECT_THAT(e.what(), HasSubstr("weights.txt: vertex 1"));
  }
}

}  // namespace
}  // namespace ccm
