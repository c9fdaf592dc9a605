#include "crawler/learn/learner.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/learn/methods/sga.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

using testing::toyConfig;

const policy::PolicyShape kToy{2, 2};

// Every registered method (learn/method.hpp): a new method gets these tests by registering.
class AllMethods : public ::testing::TestWithParam<std::string> {};

std::uint64_t budgetFor(const std::string& m) {
  return m == "ga-is" ? 1800 : 2000;
}

TEST_P(AllMethods, SameSeedSameRecordsBitForBit) {
  const LearnerConfig c = toyConfig(GetParam());
  env::ToyCrawlerEnv e1, e2, e3;
  const std::uint64_t budget = budgetFor(GetParam());
  auto a = makeLearner(c, kToy, 0, budget);
  auto b = makeLearner(c, kToy, 0, budget);
  auto other = makeLearner(c, kToy, 1, budget);
  std::vector<Record> streamed;
  a->run(e1, budgetFor(GetParam()), [&](const Record& r) { streamed.push_back(r); });
  b->run(e2, budgetFor(GetParam()));
  other->run(e3, budgetFor(GetParam()));
  ASSERT_EQ(a->records().size(), b->records().size());
  for (std::size_t i = 0; i < a->records().size(); ++i) {
    EXPECT_TRUE(a->records()[i] == b->records()[i]) << "record " << i;
    EXPECT_TRUE(a->records()[i] == streamed[i]) << "record " << i;
  }
  EXPECT_EQ(a->bestParameters(), b->bestParameters());
  EXPECT_NE(a->bestParameters(), other->bestParameters());
}

TEST_P(AllMethods, ResumedRunEqualsUninterruptedRun) {
  const LearnerConfig c = toyConfig(GetParam());
  const std::uint64_t budget = budgetFor(GetParam());
  env::ToyCrawlerEnv e1, e2;
  auto whole = makeLearner(c, kToy, 42, budget);
  whole->run(e1, budget);

  auto first = makeLearner(c, kToy, 42, budget);
  EXPECT_FALSE(first->run(e2, budget, {}, 3));  // interrupted after 3 iterations
  const std::string path = testing::tempPath(GetParam() + "_resume.ckpt");
  first->save(path);
  first.reset();
  auto resumed = Learner::load(path);
  env::ToyCrawlerEnv e3;  // a fresh env, as after a restart
  EXPECT_TRUE(resumed->run(e3, budget));

  ASSERT_EQ(whole->records().size(), resumed->records().size());
  for (std::size_t i = 0; i < whole->records().size(); ++i)
    EXPECT_TRUE(whole->records()[i] == resumed->records()[i]) << "record " << i;
  EXPECT_EQ(whole->bestParameters(), resumed->bestParameters());
  EXPECT_EQ(whole->envSteps(), resumed->envSteps());
  // the whole state, bit for bit; CMA-ES's bytes are not canonical (pagmo archives a buffer
  // it allocates uninitialised and never reads: peers/pagmo_ask_tell.hpp), so there the state is
  // compared by what it does next
  if (GetParam() != "cmaes") {
    EXPECT_EQ(whole->serialize(), resumed->serialize());
  }
  env::ToyCrawlerEnv e4, e5;
  whole->run(e4, 2 * budget);
  resumed->run(e5, 2 * budget);
  ASSERT_EQ(whole->records().size(), resumed->records().size());
  for (std::size_t i = 0; i < whole->records().size(); ++i)
    EXPECT_TRUE(whole->records()[i] == resumed->records()[i]) << "record " << i << " after more";
  EXPECT_EQ(whole->bestParameters(), resumed->bestParameters());
}

// A run on a pool of threads is the serial run, bit for bit (seeds drawn before the parallel
// region, episodes written back and charged in request order), and a run checkpointed on one
// thread count resumes exactly on another.
TEST_P(AllMethods, ThreadsChangeNothing) {
  const LearnerConfig c = toyConfig(GetParam());
  const std::uint64_t budget = budgetFor(GetParam());
  env::ToyCrawlerEnv e1;
  auto serial = makeLearner(c, kToy, 9, budget);
  serial->run(e1, budget);
  auto toyFactory = [] { return std::make_unique<env::ToyCrawlerEnv>(); };
  for (int threads : {2, 3}) {
    env::ToyCrawlerEnv e2;
    EnvPool pool(e2, toyFactory, threads);
    auto parallel = makeLearner(c, kToy, 9, budget);
    parallel->run(pool, budget);
    ASSERT_EQ(serial->records().size(), parallel->records().size()) << threads;
    for (std::size_t i = 0; i < serial->records().size(); ++i)
      EXPECT_TRUE(serial->records()[i] == parallel->records()[i]) << "record " << i;
    EXPECT_EQ(serial->bestParameters(), parallel->bestParameters());
    EXPECT_EQ(serial->envSteps(), parallel->envSteps());
    EXPECT_EQ(serial->episodes(), parallel->episodes());
    if (GetParam() != "cmaes") {
      EXPECT_EQ(serial->serialize(), parallel->serialize());
    }
  }
  // interrupted with 2 threads, resumed with 1: the serial run
  env::ToyCrawlerEnv e3;
  EnvPool pool(e3, toyFactory, 2);
  auto first = makeLearner(c, kToy, 9, budget);
  EXPECT_FALSE(first->run(pool, budget, {}, 3));
  const std::string path = testing::tempPath(GetParam() + "_threads.ckpt");
  first->save(path);
  auto resumed = Learner::load(path);
  env::ToyCrawlerEnv e4;
  EXPECT_TRUE(resumed->run(e4, budget));
  ASSERT_EQ(serial->records().size(), resumed->records().size());
  for (std::size_t i = 0; i < serial->records().size(); ++i)
    EXPECT_TRUE(serial->records()[i] == resumed->records()[i]) << "record " << i;
  EXPECT_EQ(serial->bestParameters(), resumed->bestParameters());
}

TEST_P(AllMethods, EvaluationStepsAreNotCharged) {
  LearnerConfig c = toyConfig(GetParam());
  env::ToyCrawlerEnv e;
  auto l = makeLearner(c, kToy, 3);
  EXPECT_TRUE(l->run(e, 1500));
  // the budget is a hard cap: spent up to less than one more iteration, never passed
  EXPECT_LE(l->envSteps(), 1500u);
  EXPECT_GT(l->envSteps() + l->nextIterationSteps(), 1500u);
  EXPECT_EQ(e.totalSteps(), l->envSteps() + l->evalSteps());
  const auto& rec = l->records();
  ASSERT_GE(rec.size(), 3u);
  EXPECT_EQ(rec.front().env_steps, 0u);
  EXPECT_EQ(rec.back().env_steps, l->envSteps());
  for (std::size_t i = 1; i < rec.size(); ++i) {
    EXPECT_GT(rec[i].env_steps, rec[i - 1].env_steps);
    EXPECT_EQ(rec[i].eval_env_steps - rec[i - 1].eval_env_steps,
              std::uint64_t(c.eval.episodes * c.eval.episode_steps));
  }
  // evaluation uses its own stream: more evaluation episodes do not change the learning
  LearnerConfig c2 = c;
  c2.eval.episodes = 1;
  env::ToyCrawlerEnv e2;
  auto l2 = makeLearner(c2, kToy, 3);
  l2->run(e2, 1500);
  EXPECT_EQ(l->bestParameters(), l2->bestParameters());
}

TEST_P(AllMethods, TheBudgetIsAHardCapAndTheFirstIterationMustFitInIt) {
  const LearnerConfig c = toyConfig(GetParam());
  const std::uint64_t first = firstIterationSteps(c);
  if (GetParam() == "sga") {
    EXPECT_EQ(first, 20u);
  } else if (GetParam() == "ga-is" || GetParam() == "naive-ga") {
    EXPECT_EQ(first, 30u * 20u);
  }
  {
    env::ToyCrawlerEnv e;
    auto l = makeLearner(c, kToy, 5);
    EXPECT_EQ(l->nextIterationSteps(), first);
    try {
      l->run(e, first - 1);
      ADD_FAILURE() << "a budget below the first iteration was accepted";
    } catch (const std::invalid_argument& err) {
      EXPECT_NE(std::string(err.what()).find(std::to_string(first) + " env steps"),
                std::string::npos)
          << err.what();
    }
    EXPECT_EQ(e.totalSteps(), 0u) << "work done before the refusal";
  }
  // budgets that are and are not multiples of an iteration's cost: never passed, and stopped
  // only when the next iteration would pass it
  for (std::uint64_t budget :
       {first, first + 1, first + 39, first + 40, first + 999, 5000 + first}) {
    env::ToyCrawlerEnv e;
    auto l = makeLearner(c, kToy, 5);
    while (!l->run(e, budget, {}, 1)) {
    }
    EXPECT_LE(l->envSteps(), budget) << budget;
    EXPECT_GT(l->envSteps() + l->nextIterationSteps(), budget) << budget;
    EXPECT_EQ(l->records().back().env_steps, l->envSteps()) << "final record at the end";
    EXPECT_TRUE(l->run(e, budget)) << "a spent budget stays spent";
  }
}

INSTANTIATE_TEST_SUITE_P(Learners, AllMethods, ::testing::ValuesIn(methodNames()),
                         [](const auto& param_info) {
                           std::string s = param_info.param;
                           for (char& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

TEST(Learner, ConfigErrorsNameTheField) {
  LearnerConfig c;
  c.settingsAs<GaSettings>().population = 2;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("population must be in [3, 100000]"), std::string::npos)
        << e.what();
  }
  try {
    c.set("population", 2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("population"), std::string::npos) << e.what();
  }
  c = LearnerConfig("sga");
  c.settingsAs<SgaSettings>().trace_decay = 1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_THROW(makeLearner(c, kToy, 0), std::invalid_argument);
  EXPECT_THROW(c.set("population", 30), std::invalid_argument) << "not an SGA setting";
  EXPECT_THROW(c.set("sga_rate", "fast"), std::invalid_argument) << "wrong type";
  EXPECT_THROW(LearnerConfig("cma"), std::invalid_argument);
  EXPECT_THROW(c.settingsAs<GaSettings>(), std::invalid_argument);
}

TEST(Learner, EnvShapeMismatchIsAnError) {
  env::TargetEnv e(Eigen::VectorXd::Constant(3, 0.5), Eigen::VectorXd::Constant(2, 0.5));
  auto l = makeLearner(toyConfig("sga"), kToy, 0);
  EXPECT_THROW(l->run(e, 100), std::invalid_argument);
}

TEST(Learner, CorruptCheckpointIsACheckpointError) {
  env::ToyCrawlerEnv e;
  auto l = makeLearner(toyConfig("ga-is"), kToy, 0);
  l->run(e, 700);
  const std::string path = testing::tempPath("learner_corrupt.ckpt");
  l->save(path);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  EXPECT_THROW(Learner::load(path), CheckpointError);
  // a valid container holding garbage is also caught
  writeCheckpointFile(path, "garbage payload");
  EXPECT_THROW(Learner::load(path), CheckpointError);
}

}  // namespace
}  // namespace crawler::learn
