// Tests of lib/crawler/io/training_run.hpp: a training run as a folder, on the toy crawler.
#include "crawler/io/training_run.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/learner.hpp"

namespace crawler::io {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class TrainingRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("crawler_training_run_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir / "a");
    fs::create_directories(dir / "b");
    config.eval.every = 600;
    config.eval.episodes = 3;
    subject.urdf = "(toy)";
    subject.env_description = env.describe();
  }
  void TearDown() override { fs::remove_all(dir); }

  fs::path dir;
  env::ToyCrawlerEnv env;
  learn::LearnerConfig config{"ga-is"};
  policy::PolicyShape shape{2, 2};
  RunSubject subject;
};

TEST_F(TrainingRunTest, RunsToItsBudgetAndWritesItsThreeFiles) {
  learn::EnvPool pool(env);
  TrainingRun run = TrainingRun::start(dir / "a", config, shape, 3, 3000, subject);
  int records = 0;
  EXPECT_EQ(run.run(pool, 3000, [&](const learn::Record&) {
    ++records;
    EXPECT_TRUE(fs::exists(dir / "a" / "checkpoint.bin")) << "saved before each record is told";
  }), TrainingRun::End::Budget);
  EXPECT_GE(records, 4);
  EXPECT_LE(run.learner().envSteps(), 3000u);
  for (const char* f : {TrainingRun::kCheckpoint, TrainingRun::kCurve, TrainingRun::kPolicy})
    EXPECT_TRUE(fs::exists(dir / "a" / f)) << f;
  const PolicyFile pf = loadPolicyFile((dir / "a" / "policy.json").string());
  EXPECT_EQ(pf.theta, run.learner().bestParameters());
  EXPECT_EQ(pf.urdf, "(toy)");
}

TEST_F(TrainingRunTest, AStoppedRunResumedEqualsAnUninterruptedOneByteForByte) {
  learn::EnvPool pool(env);
  TrainingRun whole = TrainingRun::start(dir / "a", config, shape, 5, 4000, subject);
  ASSERT_EQ(whole.run(pool, 4000), TrainingRun::End::Budget);

  TrainingRun first = TrainingRun::start(dir / "b", config, shape, 5, 4000, subject);
  int iterations = 0;
  ASSERT_EQ(first.run(pool, 4000, {}, [&](const learn::Learner&) { return ++iterations < 20; }),
            TrainingRun::End::Stopped);
  EXPECT_LT(first.learner().envSteps(), 4000u);
  ASSERT_TRUE(fs::exists(dir / "b" / "checkpoint.bin")) << "a stopped run is saved";
  TrainingRun again = TrainingRun::resume(dir / "b", config, shape, 5, 4000, subject);
  EXPECT_EQ(again.learner().envSteps(), first.learner().envSteps());
  ASSERT_EQ(again.run(pool, 4000), TrainingRun::End::Budget);
  for (const char* f : {TrainingRun::kCheckpoint, TrainingRun::kCurve, TrainingRun::kPolicy})
    EXPECT_EQ(slurp(dir / "a" / f), slurp(dir / "b" / f)) << f;
}

TEST_F(TrainingRunTest, ResumeNamesEveryDifferenceWithTheCallersNames) {
  learn::EnvPool pool(env);
  TrainingRun run = TrainingRun::start(dir / "a", config, shape, 5, 1200, subject);
  run.run(pool, 1200);
  learn::LearnerConfig other = config;
  other.set("population", 40);
  try {
    TrainingRun::resume(dir / "a", other, shape, 6, 5000, subject);
    FAIL() << "resumed with other settings";
  } catch (const TrainingRunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--population 30 in the checkpoint, 40 now"), std::string::npos) << m;
    EXPECT_NE(m.find("--seed 5 in the checkpoint, 6 now"), std::string::npos) << m;
    EXPECT_NE(m.find("its options.toml"), std::string::npos) << m;
  }
  RunNames python;
  python.name = [](const std::string& key) { return key; };
  python.again = "pass the arguments of the original run";
  try {
    TrainingRun::resume(dir / "a", other, shape, 5, 5000, subject, python);
    FAIL() << "resumed with other settings";
  } catch (const TrainingRunError& e) {
    EXPECT_NE(std::string(e.what()).find("population 30 in the checkpoint, 40 now); pass the "
                                         "arguments of the original run"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(TrainingRun::resume(dir / "a", config, shape, 5, 600, subject), TrainingRunError)
      << "a run cannot be shortened";
  EXPECT_THROW(TrainingRun::resume(dir / "a", config, policy::PolicyShape{3, 2}, 5, 5000, subject),
               TrainingRunError);
  RunSubject elsewhere = subject;
  elsewhere.urdf = "/robots/other.urdf";
  EXPECT_THROW(TrainingRun::resume(dir / "a", config, shape, 5, 5000, elsewhere), TrainingRunError);
  EXPECT_THROW(TrainingRun::resume(dir / "b", config, shape, 5, 5000, subject), TrainingRunError)
      << "no checkpoint";
  std::ofstream(dir / "a" / "checkpoint.bin", std::ios::binary) << "not a checkpoint";
  EXPECT_THROW(TrainingRun::resume(dir / "a", config, shape, 5, 5000, subject), TrainingRunError);
}

TEST_F(TrainingRunTest, ABudgetBelowTheFirstGenerationIsRefusedBeforeAnyWork) {
  try {
    TrainingRun::checkBudget(config, 100);
    FAIL() << "100 steps cannot hold 30 x 20";
  } catch (const TrainingRunError& e) {
    EXPECT_NE(std::string(e.what()).find("--steps 100 does not cover"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--population"), std::string::npos);
  }
  EXPECT_NO_THROW(TrainingRun::checkBudget(config, 600));
}

// Every step faults: the fault rule ends the run, saved, and the message says where it is.
class FaultingEnv final : public env::Env {
 public:
  FaultingEnv() {
    spaces_.observation = {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)};
    spaces_.action = {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)};
  }
  const env::Spaces& spaces() const override { return spaces_; }
  Eigen::VectorXd reset(std::uint64_t) override { return Eigen::VectorXd::Zero(2); }
  env::StepResult step(const Eigen::VectorXd&) override {
    ++steps_;
    env::StepResult r;
    r.observation = Eigen::VectorXd::Zero(2);
    r.reward = 5.0;
    r.end = env::StepEnd::Fault;
    return r;
  }
  std::uint64_t totalSteps() const override { return steps_; }
  std::uint64_t totalSubsteps() const override { return steps_; }
  std::string describe() const override { return "faulting"; }

 private:
  env::Spaces spaces_;
  std::uint64_t steps_ = 0;
};

TEST_F(TrainingRunTest, TheFaultRuleStopsTheRunSaved) {
  FaultingEnv bad;
  learn::EnvPool pool(bad);
  subject.urdf = "/robots/bad.urdf";
  TrainingRun run = TrainingRun::start(dir / "a", config, shape, 0, 30000, subject);
  EXPECT_EQ(run.run(pool, 30000), TrainingRun::End::Faults);
  EXPECT_LT(run.learner().envSteps(), 30000u);
  EXPECT_TRUE(fs::exists(dir / "a" / "checkpoint.bin"));
  const std::string m = run.faultMessage("base speed 1e9 m/s over 50");
  EXPECT_NE(m.find("/robots/bad.urdf"), std::string::npos) << m;
  EXPECT_NE(m.find("base speed 1e9"), std::string::npos) << m;
  EXPECT_NE(m.find("the run so far is in " + (dir / "a").string()), std::string::npos) << m;
}

}  // namespace
}  // namespace crawler::io
