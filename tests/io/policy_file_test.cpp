// Tests of lib/crawler/io/policy_file.hpp's readers for replay: the URDF a policy file names,
// found where `crawler eval` and `render` look for it, and the policy for a robot.
#include "crawler/io/policy_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace crawler::io {
namespace {

namespace fs = std::filesystem;

class PolicyUrdfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("crawler_policy_urdf_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "run" / "robots");
    std::ofstream(dir / "run" / "robots" / "beside.urdf") << "<robot/>";
    std::ofstream(dir / "shipped.urdf") << "<robot/>";
    policy = (dir / "run" / "policy.json").string();
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
  std::string policy;
  PolicyFile pf;
};

TEST_F(PolicyUrdfTest, TheOverrideThenTheNamedFileThenBesideThePolicyThenTheDataFolder) {
  const auto data = [&](const std::string& p) { return (dir / fs::path(p).filename()).string(); };
  pf.urdf = "no/such.urdf";
  EXPECT_EQ(resolvePolicyUrdf(policy, pf, "given.urdf", data), "given.urdf");
  pf.urdf = (dir / "shipped.urdf").string();  // exists as named
  EXPECT_EQ(resolvePolicyUrdf(policy, pf, "", data), pf.urdf);
  pf.urdf = "robots/beside.urdf";  // relative: beside the policy's folder
  EXPECT_EQ(resolvePolicyUrdf(policy, pf, "", data),
            (dir / "run" / "robots" / "beside.urdf").string());
  pf.urdf = "robots/shipped.urdf";  // only in the data folder
  EXPECT_EQ(resolvePolicyUrdf(policy, pf, "", data), (dir / "shipped.urdf").string());
  try {
    resolvePolicyUrdf(policy, pf, "", {});  // no data folder: not found
    FAIL() << "no error";
  } catch (const PolicyFileError& e) {
    EXPECT_EQ(std::string(e.what()), policy + ": names URDF robots/shipped.urdf, which does not "
                                              "exist here; pass --urdf URDF");
  }
}

TEST_F(PolicyUrdfTest, TheToyEnvAndNoUrdfAreNamedErrors) {
  pf.urdf = "(toy)";
  EXPECT_THROW(
      {
        try {
          resolvePolicyUrdf(policy, pf, "", {});
        } catch (const PolicyFileError& e) {
          EXPECT_NE(std::string(e.what()).find("trained on the toy env"), std::string::npos);
          throw;
        }
      },
      PolicyFileError);
  pf.urdf.clear();
  EXPECT_THROW(resolvePolicyUrdf(policy, pf, "", {}), PolicyFileError);
  EXPECT_EQ(resolvePolicyUrdf(policy, pf, "x.urdf", {}), "x.urdf");
}

}  // namespace
}  // namespace crawler::io
