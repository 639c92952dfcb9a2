#include <gtest/gtest.h>

#include "world_sim/scene/procedural_warehouse.h"

namespace murmur::scene {
namespace {

TEST(ProceduralWarehouse, DefaultConfigIsValid) {
  murmur::config::Issues issues;
  ProceduralWarehouse::Config().validate(issues);
  EXPECT_TRUE(issues.empty());
}

}  // namespace
}  // namespace murmur::scene
