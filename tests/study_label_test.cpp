// A study's name carries the scene file that ran it; the same file named three ways is one study.
#include <gtest/gtest.h>

#include <filesystem>

#include "study_lookup.hpp"

namespace {

using rockcal::cli::scene_label;

TEST(SceneLabel, TheSameFileNamedThreeWaysGivesOneLabel) {
  const std::string cwd = std::filesystem::current_path().generic_string();
  EXPECT_EQ(scene_label("data/scenes/design_base.toml"), "data/scenes/design_base.toml");
  EXPECT_EQ(scene_label("./data/scenes/design_base.toml"), "data/scenes/design_base.toml");
  EXPECT_EQ(scene_label("data//scenes/../scenes/design_base.toml"), "data/scenes/design_base.toml");
  EXPECT_EQ(scene_label(cwd + "/data/scenes/design_base.toml"), "data/scenes/design_base.toml");
}

TEST(SceneLabel, AFileOutsideTheWorkingDirectoryKeepsItsWayThere) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  const std::string outside = (cwd.parent_path() / "elsewhere" / "s.toml").generic_string();
  const std::string label = scene_label(outside);
  EXPECT_EQ(label, "../elsewhere/s.toml");
  EXPECT_EQ(label.find("//"), std::string::npos);
}

}  // namespace
