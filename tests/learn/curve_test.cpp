#include "crawler/learn/curve.hpp"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

std::vector<std::string> cellsOf(const std::string& row) {
  std::stringstream s(row);
  std::string cell;
  std::vector<std::string> cells;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  return cells;
}

TEST(Curve, HeaderAndRowsRoundTrip) {
  Record r;
  r.env_steps = 1200;
  r.eval_env_steps = 400;
  r.iteration = 31;
  r.eval_mean = 0.1;
  r.eval_std = 1.0 / 3.0;
  r.best_value = -2.5;
  r.diagnostics[kEssMean] = 4.25;
  r.diagnostics[kEssMin] = 1.0;
  r.diagnostics[kExperience] = 600;
  r.diagnostics[kGuardExcluded] = 7;
  r.episodes = 90;
  r.faulted_episodes = 3;
  r.eval_faulted = 1;
  r.fell_episodes = 5;
  r.eval_fell = 2;
  const std::string path = testing::tempPath("curve.csv");
  writeCurveCsvFile(path, {r, r}, findMethod("ga-is"));
  std::ifstream f(path);
  std::string header, row;
  std::getline(f, header);
  // every shipped method's curve has the columns curve.csv always had
  for (const MethodInfo& m : methods())
    if (m.diagnostics.empty()) {
      EXPECT_EQ(curveCsvHeader(m),
                "env_steps,eval_mean,eval_std,eval_env_steps,iteration,best_value,"
                "population_mean,ess_mean,ess_min,experience,guard_excluded,episodes,"
                "faulted_episodes,eval_faulted,fell_episodes,eval_fell")
          << m.name;
    }
  EXPECT_EQ(header, curveCsvHeader(findMethod("ga-is")));
  std::getline(f, row);
  EXPECT_EQ(row, curveCsvRow(r));
  const std::vector<std::string> cells = cellsOf(row);
  ASSERT_EQ(cells.size(), 16u);
  EXPECT_EQ(cells[9], "600");  // counts print as whole numbers, as they always did
  EXPECT_EQ(cells[10], "7");
  EXPECT_EQ(cells[11], "90");
  EXPECT_EQ(cells[12], "3");
  EXPECT_EQ(cells[13], "1");
  EXPECT_EQ(cells[14], "5");
  EXPECT_EQ(cells[15], "2");
  EXPECT_EQ(cells[0], "1200");
  EXPECT_EQ(std::stod(cells[2]), 1.0 / 3.0);  // 17 digits: exact round trip
  EXPECT_EQ(cells[6], "nan");                 // population_mean unset
}

// An algorithm that adds a diagnostic of its own to SGA's (the one method a test can wrap).
class Counting : public Algorithm {
 public:
  explicit Counting(std::unique_ptr<Algorithm> inner) : inner_(std::move(inner)) {}
  std::vector<EpisodeRequest> ask(core::Rng& rng) override { return inner_->ask(rng); }
  void tell(std::vector<core::Episode> episodes, core::Rng& rng) override {
    told_ += double(episodes.size());
    inner_->tell(std::move(episodes), rng);
  }
  Eigen::VectorXd best() const override { return inner_->best(); }
  double bestValue() const override { return inner_->bestValue(); }
  std::uint64_t nextIterationSteps() const override { return inner_->nextIterationSteps(); }
  Diagnostics diagnostics() const override {
    Diagnostics d = inner_->diagnostics();
    d.push_back({name_, told_});
    return d;
  }
  void save(core::BinaryWriter& w) const override {
    inner_->save(w);
    w.f64(told_);
  }
  void load(core::BinaryReader& r) override {
    inner_->load(r);
    told_ = r.f64();
  }
  std::string name_ = "episodes_told";

 private:
  std::unique_ptr<Algorithm> inner_;
  double told_ = 0.0;
};

// A method declares a diagnostic column in its MethodInfo and reports it from diagnostics():
// curve.csv, the records and the checkpoint carry it with nothing else changed.
TEST(Curve, AMethodsOwnDiagnosticIsAColumnItDeclares) {
  static std::string reported = "episodes_told";  // what the algorithm calls its value
  MethodInfo m = findMethod("sga");
  m.name = "sga-counting";
  m.diagnostics = {{"episodes_told"}};
  m.make = [make = m.make](const MethodContext& c) {
    auto a = std::make_unique<Counting>(make(c));
    a->name_ = reported;
    return a;
  };
  registerMethod(m);
  LearnerConfig config("sga-counting");
  config.eval = {40, 2, 20};
  env::ToyCrawlerEnv e;
  Learner l(config, policy::PolicyShape{e.spaces().observation.size(), e.spaces().action.size()},
            7);
  l.run(e, 200);  // 10 episodes of 20 steps
  std::ostringstream csv;
  writeCurveCsv(csv, l.records(), l.method());
  std::stringstream lines(csv.str());
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header.substr(header.rfind(",eval_fell,")), ",eval_fell,episodes_told");
  const Record& last = l.records().back();
  ASSERT_EQ(last.diagnostics.size(), kSharedDiagnostics + 1);
  EXPECT_EQ(last.diagnostics.back(), 10.0);
  std::string last_row;
  while (std::getline(lines, row)) last_row = row;
  ASSERT_FALSE(cellsOf(last_row).empty());
  EXPECT_EQ(cellsOf(last_row).back(), "10");
  // the checkpoint keeps it, bit for bit
  const std::unique_ptr<Learner> back = Learner::deserialize(l.serialize(), "test");
  EXPECT_TRUE(back->records().back() == last);
  // a value of a column the method does not declare is the method's error, named
  reported = "undeclared";
  Learner bad(config, policy::PolicyShape{e.spaces().observation.size(), e.spaces().action.size()},
              7);
  try {
    bad.run(e, 200);
    ADD_FAILURE() << "an undeclared diagnostic was recorded";
  } catch (const std::logic_error& err) {
    EXPECT_NE(std::string(err.what()).find("sga-counting reports a diagnostic 'undeclared'"),
              std::string::npos)
        << err.what();
  }
  // a column's name must be plain and its own
  MethodInfo clash = m;
  clash.name = "sga-clash";
  clash.diagnostics = {{"ess_mean"}};
  EXPECT_THROW(registerMethod(clash), std::invalid_argument);
  clash.diagnostics = {{"a,b"}};
  EXPECT_THROW(registerMethod(clash), std::invalid_argument);
}

}  // namespace
}  // namespace crawler::learn
