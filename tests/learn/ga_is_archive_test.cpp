// GA-IS with an experience archive (ArchiveValuation) and the ESS guard.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "crawler/env/toy_env.hpp"
#include "crawler/is/estimators.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

using testing::toyConfig;
const policy::PolicyShape kToy{2, 2};

LearnerConfig archiveConfig(int archive, double guard = 0.0, int children = 10) {
  LearnerConfig c = toyConfig("ga-is");
  c.set("archive", archive);
  c.set("ess_guard", guard);
  c.set("children", children);
  return c;
}

const ArchiveValuation& archiveOf(Learner& l) {
  return l.algorithmAs<MggGa>().valuationAs<ArchiveValuation>();
}

// Shelton's estimator written out over the archive, from the stored episodes and behaviour
// policies alone: w_i = Pr(h_i | theta) / sum_k Pr(h_i | theta_k), value = sum w_i R_i / sum w_i.
is::Estimate direct(const is::LikelihoodCache& archive, const Eigen::VectorXd& theta) {
  // the archive's kernel (the batch kernel: is/batch_likelihood.hpp), within its float tolerance
  // of the double-precision reference
  EXPECT_EQ(archive.kernel(), is::LikelihoodKernel::batch);
  const int n = archive.size();
  const is::KernelPolicy target = archive.prepare(theta);
  std::vector<is::KernelPolicy> behaviours;
  for (int k = 0; k < n; ++k) behaviours.push_back(archive.prepare(archive.theta(k)));
  std::vector<const is::KernelPolicy*> all;
  for (const is::KernelPolicy& b : behaviours) all.push_back(&b);
  Eigen::VectorXd log_w(n), returns(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd behaviour = archive.logLikelihoodsOf(all, archive.episode(i));
    const double lik = archive.logLikelihood(target, archive.episode(i));
    EXPECT_NEAR(lik, target.policy->logProbEpisode(archive.episode(i)), 1e-4);
    log_w(i) = lik - is::logSumExp(behaviour);
    returns(i) = archive.episode(i).meanReward();
  }
  return is::weightedIs(log_w, returns);
}

TEST(GaIsArchive, KeepsTheLastKEpisodesAndValuesEveryoneOverAllOfThem) {
  Learner l(archiveConfig(50), kToy, 3);
  env::ToyCrawlerEnv e;
  l.run(e, 600, {}, 1);  // the initial population: 30 episodes
  EXPECT_EQ(archiveOf(l).archive().size(), 30);
  l.run(e, 600 + 5 * 40);  // 5 generations: 2 fresh episodes each
  EXPECT_EQ(archiveOf(l).archive().size(), 40);
  l.run(e, 600 + 40 * 40);  // full: the oldest are replaced
  const ArchiveValuation& v = archiveOf(l);
  ASSERT_EQ(v.archive().size(), 50);
  EXPECT_EQ(l.records().back().diagnostics[kExperience], 50.0);
  // the archive matrix and every member's column against recomputation (same arithmetic)
  EXPECT_EQ(v.archive().logLikelihoods(), v.archive().recomputeMatrix());
  const std::vector<is::Estimate> members = v.memberEstimates();
  ASSERT_EQ(members.size(), 30u);
  for (int j = 0; j < v.size(); ++j) {
    const is::KernelPolicy p = v.archive().prepare(v.member(j));
    const Eigen::VectorXd col = v.memberLogLikelihoods(j);
    for (int i = 0; i < v.archive().size(); ++i)
      ASSERT_EQ(col(i), v.archive().logLikelihood(p, v.archive().episode(i)))
          << "member " << j << " ep " << i;
    // a member's value is Shelton's estimate over the whole archive, re-estimated as it changes
    const is::Estimate d = direct(v.archive(), v.member(j));
    EXPECT_NEAR(members[std::size_t(j)].value, d.value, 1e-9 * std::max(1.0, std::abs(d.value)));
    EXPECT_NEAR(members[std::size_t(j)].ess, d.ess, 1e-9 * d.ess);
    EXPECT_NEAR(v.estimate(v.member(j)).value, d.value, 1e-9 * std::max(1.0, std::abs(d.value)));
  }
  // the learner's best is the member with the highest archive value
  double top = -1e300;
  for (const auto& m : members) top = std::max(top, m.value);
  EXPECT_EQ(l.bestValue(), top);
}

TEST(GaIsArchive, ChildrensValuesUseTheWholeArchiveAndTheirEssCanExceedThePopulation) {
  Learner l(archiveConfig(200), kToy, 4);
  std::vector<GenerationInfo> gens;
  l.algorithmAs<MggGa>().setGenerationObserver([&](const GenerationInfo& g) { gens.push_back(g); });
  env::ToyCrawlerEnv e;
  l.run(e, 600 + 120 * 40);
  ASSERT_EQ(gens.size(), 120u);
  double max_ess = 0.0;
  for (const GenerationInfo& g : gens)
    for (const auto& c : g.child_estimates) {
      EXPECT_GE(c.ess, 1.0 - 1e-9);
      EXPECT_LE(c.ess, 200.0 + 1e-9);
      max_ess = std::max(max_ess, c.ess);
    }
  EXPECT_GT(max_ess, 30.0);  // more effective episodes than the paper's pool can hold
  // the last generation's children, valued again now: the archive has changed since by the two
  // survivors' episodes, so the values are recomputed from it, matching the written-out form
  const ArchiveValuation& v = archiveOf(l);
  for (const Eigen::VectorXd& c : gens.back().children) {
    const is::Estimate d = direct(v.archive(), c);
    EXPECT_NEAR(v.estimate(c).value, d.value, 1e-9 * std::max(1.0, std::abs(d.value)));
  }
}

TEST(GaIsArchive, TheEssGuardKeepsLowEssChildrenFromReplacingParents) {
  const double guard = 4.0;
  Learner l(archiveConfig(100, guard), kToy, 5);
  std::uint64_t excluded = 0, survivors_from_children = 0;
  l.algorithmAs<MggGa>().setGenerationObserver([&](const GenerationInfo& g) {
    for (const auto& c : g.child_estimates) excluded += c.ess < guard ? 1 : 0;
    for (int f : {g.survivors.best, g.survivors.second}) {
      if (f < 2) continue;  // a parent stays
      ++survivors_from_children;
      EXPECT_GE(g.child_estimates[std::size_t(f - 2)].ess, guard);
    }
  });
  env::ToyCrawlerEnv e;
  l.run(e, 600 + 150 * 40);
  EXPECT_GT(excluded, 0u);                 // the guard fired
  EXPECT_GT(survivors_from_children, 0u);  // and children still got in
  EXPECT_EQ(l.records().back().diagnostics[kGuardExcluded], double(excluded));
  const std::vector<double> now = diagnosticValues(l.method(), l.algorithm().diagnostics());
  EXPECT_EQ(now[kGuardExcluded], double(excluded));
}

TEST(GaIsArchive, ResumesExactlyFromACheckpoint) {
  const LearnerConfig c = archiveConfig(60, 2.0, 15);
  env::ToyCrawlerEnv e1, e2, e3;
  Learner whole(c, kToy, 9);
  whole.run(e1, 5000);
  auto first = makeLearner(c, kToy, 9);
  first->run(e2, 5000, {}, 45);  // past the point where the archive is full
  ASSERT_EQ(archiveOf(*first).archive().size(), 60);
  const std::string path = testing::tempPath("archive_resume.ckpt");
  first->save(path);
  auto resumed = Learner::load(path);
  EXPECT_EQ(resumed->config().settingsAs<GaIsSettings>().archive, 60);
  resumed->run(e3, 5000);
  EXPECT_EQ(whole.serialize(), resumed->serialize());
  EXPECT_EQ(whole.records(), resumed->records());
}

// Format 8 differs from 9 only in the periodic class's archive likelihoods (reference, then the
// batch kernel): a version-8 checkpoint resumes, unless it is such a run. 9 differs from 10 only
// in the fall counts it lacks: a version-9 checkpoint resumes as one with no falls counted; 10
// from 11 in the GA's box it lacks: a version-10 checkpoint resumes with the box off; 11 from 12
// in GA-IS's survivors rule: a version-11 checkpoint resumes with "replace"; 12 from 13 in its
// recommendation: a version-12 checkpoint resumes with recommend_ess 0.
TEST(GaIsArchive, AVersion8CheckpointResumesUnlessItIsAnArchiveInThePeriodicClass) {
  const auto asVersion = [](const std::string& path, char version) {
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(8);  // after the magic (learn/checkpoint.hpp)
    f.put(version);
  };
  const policy::PolicyShape periodic{2, 2, &policy::findPolicyClass("periodic-gaussian")};
  for (const policy::PolicyShape& shape : {kToy, periodic}) {
    for (const int archive : {0, 60}) {
      env::ToyCrawlerEnv e;
      Learner l(archive ? archiveConfig(archive) : toyConfig("ga-is"), shape, 9);
      l.run(e, 1200);
      const std::string path = testing::tempPath("version8.ckpt");
      writeCheckpointFile(path, l.serialize(12));  // without the recommendation (13)
      asVersion(path, 12);
      EXPECT_EQ(Learner::load(path)->serialize(), l.serialize())
          << shape.policy_class->name() << ", archive " << archive;
      writeCheckpointFile(path, l.serialize(11));  // without the survivors rule (12)
      asVersion(path, 11);
      EXPECT_EQ(Learner::load(path)->serialize(), l.serialize())
          << shape.policy_class->name() << ", archive " << archive;
      writeCheckpointFile(path, l.serialize(10));  // without the GA's box (11)
      asVersion(path, 10);
      EXPECT_EQ(Learner::load(path)->serialize(), l.serialize())
          << shape.policy_class->name() << ", archive " << archive;
      writeCheckpointFile(path, l.serialize(9));  // the layout of 8 and 9
      asVersion(path, 9);
      EXPECT_EQ(Learner::load(path)->serialize(), l.serialize())
          << shape.policy_class->name() << ", archive " << archive;
      asVersion(path, 8);
      if (archive && shape == periodic) {
        try {
          Learner::load(path);
          ADD_FAILURE() << "a version-8 periodic archive run was resumed";
        } catch (const CheckpointError& err) {
          const std::string what = err.what();
          EXPECT_EQ(what.rfind(path, 0), 0u) << what;
          EXPECT_NE(what.find("version 8 holds GA-IS over an experience archive in the periodic "
                              "class"),
                    std::string::npos)
              << what;
          EXPECT_NE(what.find("start the run again"), std::string::npos) << what;
          EXPECT_EQ(what.find("corrupt"), std::string::npos) << what;
        }
      } else {
        EXPECT_EQ(Learner::load(path)->serialize(), l.serialize())
            << shape.policy_class->name() << ", archive " << archive;
      }
      asVersion(path, 7);
      EXPECT_THROW(Learner::load(path), CheckpointError);
    }
  }
}

// survivors = confirm: a survivor's fresh episode joins the archive whoever keeps the slot, and
// the survivor takes its parent's slot exactly when its value over the grown archive (Shelton's,
// written out) is at least the parent's; "replace" (the paper) takes the slot regardless.
TEST(GaIsArchive, ConfirmLetsASurvivorInOnlyWhenItsValueWithItsOwnEpisodeIsAtLeastTheParents) {
  env::ToyCrawlerEnv e;
  core::Rng rng(21);
  std::vector<Eigen::VectorXd> members;
  std::vector<core::Episode> episodes;
  for (int j = 0; j < 30; ++j) {
    Eigen::VectorXd t(kToy.parameterCount());
    for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = 2.0 * core::standardNormal(rng);
    episodes.push_back(runEpisode(e, *kToy.make(t), 20, std::uint64_t(j), rng));
    members.push_back(t);
  }
  Eigen::VectorXd candidate = members[3];
  candidate.array() += 0.5;  // a child of member 3, far enough that its own episode is its own
  const core::Episode ran = runEpisode(e, *kToy.make(candidate), 20, 99, rng);
  int accepted = 0, rejected = 0;
  for (const bool confirm : {false, true}) {
    for (const double reward : {-5.0, 5.0, 0.0}) {  // a poor, a good and a middling episode
      ArchiveValuation v(kToy, 100, 0.0, 0.0, confirm);
      v.initialise(members, episodes);
      core::Episode fresh = ran;
      if (reward != 0.0) fresh.rewards.setConstant(reward);
      v.replace(3, candidate, is::Estimate{}, &fresh);
      ASSERT_EQ(v.archive().size(), 31);  // the episode is data either way
      EXPECT_EQ(v.archive().theta(30), candidate);
      const double c = direct(v.archive(), candidate).value;
      const double p = direct(v.archive(), members[3]).value;
      const bool in = v.member(3) == candidate;
      if (!confirm) {
        EXPECT_TRUE(in) << reward;
      } else {
        EXPECT_EQ(in, c >= p) << "reward " << reward << ": " << c << " against " << p;
        EXPECT_EQ(v.rejected(), in ? 0u : 1u);
        (in ? accepted : rejected) += 1;
      }
      if (reward < 0.0 && confirm) {
        EXPECT_FALSE(in);
      }
      if (reward > 0.0) {
        EXPECT_TRUE(in);
      }
      // every member's column against recomputation, the kept or the new member's alike
      for (int j = 0; j < v.size(); ++j) {
        const is::KernelPolicy m = v.archive().prepare(v.member(j));
        for (int i = 0; i < v.archive().size(); ++i)
          ASSERT_EQ(v.memberLogLikelihoods(j)(i),
                    v.archive().logLikelihood(m, v.archive().episode(i)))
              << "member " << j << " ep " << i;
      }
    }
  }
  EXPECT_GE(accepted, 1);
  EXPECT_GE(rejected, 1);
}

// In a run, confirm keeps some survivors out, lets others in, and resumes bit for bit.
TEST(GaIsArchive, ConfirmRunsResumeExactlyAndKeepSomeSurvivorsOut) {
  LearnerConfig c = archiveConfig(100);
  c.set("survivors", std::string("confirm"));
  env::ToyCrawlerEnv e1, e2, e3;
  Learner whole(c, kToy, 7);
  whole.run(e1, 600 + 100 * 40);
  const ArchiveValuation& v = archiveOf(whole);
  EXPECT_TRUE(v.confirms());
  EXPECT_GT(v.rejected(), 0u);
  EXPECT_LT(v.rejected(), 2u * 100u);
  EXPECT_EQ(v.archive().size(), 100);
  // past the ring's first turn, kept and new members' columns alike match recomputation
  for (int j = 0; j < v.size(); ++j) {
    const is::KernelPolicy m = v.archive().prepare(v.member(j));
    for (int i = 0; i < v.archive().size(); ++i)
      ASSERT_EQ(v.memberLogLikelihoods(j)(i), v.archive().logLikelihood(m, v.archive().episode(i)))
          << "member " << j << " ep " << i;
  }
  auto first = makeLearner(c, kToy, 7);
  first->run(e2, 600 + 100 * 40, {}, 50);
  const std::string path = testing::tempPath("confirm_resume.ckpt");
  first->save(path);
  auto resumed = Learner::load(path);
  EXPECT_EQ(resumed->config().settingsAs<GaIsSettings>().survivors, "confirm");
  resumed->run(e3, 600 + 100 * 40);
  EXPECT_EQ(whole.serialize(), resumed->serialize());
  LearnerConfig pool = toyConfig("ga-is");
  pool.set("survivors", std::string("confirm"));
  EXPECT_THROW(Learner(pool, kToy, 1), std::invalid_argument);  // the paper's pool: refused
}

// recommend_ess: the recommended policy is the member with the highest value under weights
// tempered to reach that ESS (the tempering of is::temperedWeightedIs, over the archive's or the
// pool's own weights), and nothing the GA does changes: the same population and episodes, bit
// for bit, as a run without it. Over a run the two recommendations differ at some record, so a
// recommendation that ignored the setting would fail here.
TEST(GaIsArchive, RecommendEssPicksTheHighestTemperedValueAndChangesNoChoiceOfTheGa) {
  for (const int archive : {0, 100}) {
    LearnerConfig plain = archiveConfig(archive);
    LearnerConfig tempered = plain;
    tempered.set("recommend_ess", 10.0);
    env::ToyCrawlerEnv e1, e2;
    Learner a(plain, kToy, 11), b(tempered, kToy, 11);
    int differed = 0;
    for (int stage = 1; stage <= 12; ++stage) {
      const std::uint64_t budget = 600 + std::uint64_t(stage) * 10 * 40;
      a.run(e1, budget);
      b.run(e2, budget);
      const MggGa& ga = a.algorithmAs<MggGa>();
      const MggGa& gb = b.algorithmAs<MggGa>();
      ASSERT_EQ(ga.population(), gb.population()) << "archive " << archive << ", stage " << stage;
      ASSERT_EQ(a.envSteps(), b.envSteps());
      // the recommendation against the tempered values written out from the stored weights
      Eigen::VectorXd log_mix, returns;
      std::vector<Eigen::VectorXd> columns;
      if (archive) {
        const ArchiveValuation& v = gb.valuationAs<ArchiveValuation>();
        ASSERT_EQ(v.archive().returns(), ga.valuationAs<ArchiveValuation>().archive().returns());
        log_mix = v.archive().logMixtures();
        returns = v.archive().returns();
        for (int j = 0; j < v.size(); ++j) columns.push_back(v.memberLogLikelihoods(j));
      } else {
        const PoolValuation& v = gb.valuationAs<PoolValuation>();
        log_mix = v.pool().logMixtures();
        returns = v.pool().returns();
        for (int j = 0; j < v.size(); ++j) columns.push_back(v.pool().logLikelihoods().col(j));
      }
      double top = -std::numeric_limits<double>::infinity();
      int top_j = -1;
      for (int j = 0; j < int(columns.size()); ++j) {
        const is::Estimate t = is::temperedWeightedIs(columns[j] - log_mix, returns, 10.0);
        EXPECT_GE(t.ess, 10.0 - 1e-6);
        if (t.value > top) top = t.value, top_j = j;
      }
      EXPECT_EQ(b.bestParameters(), gb.population().at(std::size_t(top_j))) << "stage " << stage;
      EXPECT_NEAR(b.bestValue(), top, 1e-12);
      differed += a.bestParameters() != b.bestParameters();
    }
    EXPECT_GE(differed, 1) << "archive " << archive;
    // the record of each evaluation: the same steps and iterations, the recommendation's own
    // evaluation
    ASSERT_EQ(a.records().size(), b.records().size());
    for (std::size_t r = 0; r < a.records().size(); ++r) {
      EXPECT_EQ(a.records()[r].env_steps, b.records()[r].env_steps);
      EXPECT_EQ(a.records()[r].iteration, b.records()[r].iteration);
    }
  }
  LearnerConfig pd = toyConfig("ga-is");
  pd.set("estimator", "per-decision");
  pd.set("recommend_ess", 5.0);
  EXPECT_THROW(Learner(pd, kToy, 1), std::invalid_argument);
}

TEST(GaIsArchive, RefusesAnArchiveSmallerThanThePopulationOrWithPerDecision) {
  EXPECT_THROW(Learner(archiveConfig(29), kToy, 1), std::invalid_argument);
  LearnerConfig pd = archiveConfig(100);
  pd.set("estimator", "per-decision");
  EXPECT_THROW(Learner(pd, kToy, 1), std::invalid_argument);
  EXPECT_NO_THROW(Learner(archiveConfig(30), kToy, 1));
}

TEST(GaIsArchive, BeatsRandomSearchWithTheSameBudgetOnTheToyCrawler) {
  // The true values (50 episodes) of the learner's best and of the best of random search with
  // the same budget (learn/test_util.hpp), averaged over 3 seeds of 7,000 steps. Measured over
  // seeds 0-19: learnt 0.279 per step (sd 0.070 per seed), random search 0.043 (0.025), the
  // difference 0.236 (0.074); over seeds 0-2 0.267. The margin, 0.10 per step (20 % of the
  // optimum 0.5), is what a mean of 3 seeds fell below in 0.2 % of bootstrap draws.
  const auto [learnt, random] =
      testing::learntAndRandomOnToy(archiveConfig(300, 0.0, 30), kToy, 7000, 3);
  EXPECT_GE(learnt - random, 0.10) << "random search " << random << ", learnt " << learnt;
}

}  // namespace
}  // namespace crawler::learn
