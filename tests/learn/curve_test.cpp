#include "crawler/learn/curve.hpp"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace crawler::learn {
namespace {

TEST(Curve, HeaderAndRowsRoundTrip) {
  Record r;
  r.env_steps = 1200;
  r.eval_env_steps = 400;
  r.iteration = 31;
  r.eval_mean = 0.1;
  r.eval_std = 1.0 / 3.0;
  r.best_value = -2.5;
  r.ess_mean = 4.25;
  r.ess_min = 1.0;
  r.experience = 600;
  r.guard_excluded = 7;
  r.episodes = 90;
  r.faulted_episodes = 3;
  r.eval_faulted = 1;
  const std::string path = testing::tempPath("curve.csv");
  writeCurveCsvFile(path, {r, r});
  std::ifstream f(path);
  std::string header, row;
  std::getline(f, header);
  EXPECT_EQ(header.rfind("env_steps,eval_mean,eval_std,", 0), 0u);
  std::getline(f, row);
  EXPECT_EQ(row, curveCsvRow(r));
  std::stringstream s(row);
  std::string cell;
  std::vector<std::string> cells;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  ASSERT_EQ(cells.size(), 14u);
  EXPECT_EQ(header.substr(header.rfind(",ess_min,")),
            ",ess_min,experience,guard_excluded,episodes,faulted_episodes,eval_faulted");
  EXPECT_EQ(cells[9], "600");
  EXPECT_EQ(cells[10], "7");
  EXPECT_EQ(cells[11], "90");
  EXPECT_EQ(cells[12], "3");
  EXPECT_EQ(cells[13], "1");
  EXPECT_EQ(cells[0], "1200");
  EXPECT_EQ(std::stod(cells[2]), 1.0 / 3.0);  // 17 digits: exact round trip
  EXPECT_EQ(cells[6], "nan");                 // population_mean unset
}

}  // namespace
}  // namespace crawler::learn
