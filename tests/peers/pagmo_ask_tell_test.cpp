#include "crawler/peers/pagmo_ask_tell.hpp"

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

namespace crawler::peers {
namespace {

using Vec = Eigen::VectorXd;
using Objective = std::function<double(const Vec&)>;
constexpr PeerAlgorithm kBoth[] = {PeerAlgorithm::Cmaes, PeerAlgorithm::Xnes};

// n vectors uniform in [lo, hi]^dim.
std::vector<Vec> uniformVectors(int n, int dim, double lo, double hi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<Vec> xs(static_cast<std::size_t>(n), Vec(dim));
  for (Vec& x : xs)
    for (Eigen::Index j = 0; j < dim; ++j) x(j) = u(rng);
  return xs;
}

PeerSettings settings(int population, double sigma0, double bound) {
  PeerSettings s;
  s.population = population;
  s.sigma0 = sigma0;
  s.bound = bound;
  return s;
}

std::vector<double> evaluate(const PagmoAskTell& o, const Objective& f) {
  std::vector<double> v;
  for (const Vec& x : o.ask()) v.push_back(f(x));
  return v;
}

bool sameBits(const Vec& a, const Vec& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), std::size_t(a.size()) * sizeof(double)) == 0;
}
bool sameBits(const std::vector<Vec>& a, const std::vector<Vec>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!sameBits(a[i], b[i])) return false;
  return true;
}

// The asks of `gens` generations (the current one first) on f.
std::vector<std::vector<Vec>> asksOf(PagmoAskTell& o, const Objective& f, int gens) {
  std::vector<std::vector<Vec>> asks;
  for (int g = 0; g < gens; ++g) {
    asks.push_back(o.ask());
    o.tell(evaluate(o, f));
  }
  return asks;
}

double sphere(const Vec& x) {
  return -x.squaredNorm();
}

// The shifted ellipsoid -sum_i 10^(3 i / (dim - 1)) (x_i - c_i)^2, c_i = 2 sin(i + 1): maximum 0
// at c, axes scaled 1 to 1000 (condition number 1e3 in value).
Vec ellipsoidCentre(int dim) {
  Vec c(dim);
  for (int i = 0; i < dim; ++i) c(i) = 2.0 * std::sin(i + 1.0);
  return c;
}
double shiftedEllipsoid(const Vec& x) {
  const int dim = int(x.size());
  const Vec c = ellipsoidCentre(dim);
  double v = 0.0;
  for (int i = 0; i < dim; ++i)
    v -= std::pow(10.0, 3.0 * i / (dim - 1)) * (x(i) - c(i)) * (x(i) - c(i));
  return v;
}

PagmoAskTell small(PeerAlgorithm a, std::uint64_t seed = 5) {
  return PagmoAskTell(a, settings(6, 0.2, 2.0), uniformVectors(6, 3, -2.0, 2.0, 1), seed);
}

TEST(PeerAlgorithmNames, RoundTrip) {
  for (PeerAlgorithm a : kBoth) EXPECT_EQ(parsePeerAlgorithm(toString(a)), a);
  EXPECT_THROW(parsePeerAlgorithm("cma-es"), std::invalid_argument);
}

TEST(PeerPopulation, MinimumAndDefault) {
  EXPECT_EQ(minimumPopulation(PeerAlgorithm::Cmaes), 5);
  EXPECT_EQ(minimumPopulation(PeerAlgorithm::Xnes), 4);
  EXPECT_EQ(defaultPopulation(PeerAlgorithm::Cmaes, 30), 14);  // 4 + floor(3 ln 30) = 4 + 10
  EXPECT_EQ(defaultPopulation(PeerAlgorithm::Cmaes, 100), 17);
  EXPECT_EQ(defaultPopulation(PeerAlgorithm::Cmaes, 1), 5);  // 4, raised to the minimum
  EXPECT_EQ(defaultPopulation(PeerAlgorithm::Xnes, 1), 4);
  EXPECT_THROW(defaultPopulation(PeerAlgorithm::Xnes, 0), std::invalid_argument);
}

// Both algorithms maximise the sphere and the shifted ellipsoid in 10 dimensions (box [-5, 5],
// sigma0 0.2, lambda = defaultPopulation = 10, seed 12345) to within 1e-10 of the maximum 0;
// then every coordinate of best() is within 1e-5 of the maximiser (all axis weights are >= 1).
// Measured: CMA-ES 216 (sphere) and 362 (ellipsoid) generations, xNES 955 and 1089.
TEST(PagmoAskTell, ReachesTheOptimumOfSphereAndShiftedEllipsoid) {
  const int dim = 10;
  struct Case {
    PeerAlgorithm algorithm;
    const char* name;
    Objective f;
    Vec optimum;
    int generations;
  };
  const Case cases[] = {
      {PeerAlgorithm::Cmaes, "sphere", sphere, Vec::Zero(dim), 400},
      {PeerAlgorithm::Cmaes, "ellipsoid", shiftedEllipsoid, ellipsoidCentre(dim), 600},
      {PeerAlgorithm::Xnes, "sphere", sphere, Vec::Zero(dim), 1500},
      {PeerAlgorithm::Xnes, "ellipsoid", shiftedEllipsoid, ellipsoidCentre(dim), 1500},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(toString(c.algorithm)) + " " + c.name);
    const int pop = defaultPopulation(c.algorithm, dim);
    ASSERT_EQ(pop, 10);
    PagmoAskTell o(c.algorithm, settings(pop, 0.2, 5.0), uniformVectors(pop, dim, -5, 5, 7), 12345);
    o.tell(evaluate(o, c.f));
    const double initial_best = o.bestValue();
    for (int g = 1; g < c.generations; ++g) o.tell(evaluate(o, c.f));
    EXPECT_EQ(o.generations(), std::uint64_t(c.generations));
    EXPECT_LT(initial_best, -1.0);
    EXPECT_GE(o.bestValue(), -1e-10);
    EXPECT_LE(o.bestValue(), 0.0);
    EXPECT_LE((o.best() - c.optimum).lpNorm<Eigen::Infinity>(), 1e-5);
    EXPECT_EQ(o.bestValue(), c.f(o.best()));
  }
}

TEST(PagmoAskTell, FirstAskIsTheInitialVectorsAndAskIsIdempotent) {
  const std::vector<Vec> initial = uniformVectors(6, 3, -2.0, 2.0, 1);
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    PagmoAskTell o(a, settings(6, 0.2, 2.0), initial, 5);
    EXPECT_TRUE(sameBits(o.ask(), initial));
    for (int g = 0; g < 5; ++g) {
      const std::vector<Vec> first = o.ask();
      EXPECT_EQ(&o.ask(), &o.ask());
      EXPECT_TRUE(sameBits(o.ask(), first));
      EXPECT_TRUE(sameBits(o.ask(), first));
      o.tell(evaluate(o, sphere));
      EXPECT_FALSE(sameBits(o.ask(), first));
    }
  }
}

// A pagmo problem that logs every vector pagmo evaluates (copies share the log) and returns
// fitness -f, as PagmoAskTell does.
struct LoggingProblem {
  std::size_t dim = 0;
  double bound = 0.0;
  Objective f;
  std::shared_ptr<std::vector<Vec>> log = std::make_shared<std::vector<Vec>>();
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    log->push_back(Eigen::Map<const Vec>(x.data(), Eigen::Index(x.size())));
    return {-f(log->back())};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dim, -bound), pagmo::vector_double(dim, bound)};
  }
};

// The replay is exact: N tells ask, to the bit, the vectors pagmo itself evaluates in one
// callback-driven evolve of N generations on the same initial population, seed and settings.
// (This holds when lambda * dim is even, as here: evolve's std::normal_distribution is local to
// the call and draws normals in pairs, so with an odd count one gen = 1 call drops a spare normal
// that one gen = N call would use in its next generation; the run is then as valid, but another.)
TEST(PagmoAskTell, AsksWhatPagmosOwnEvolveEvaluates) {
  const int pop = 6, dim = 3, gens = 40;
  const unsigned seed = 5;  // < 2^32: folds to itself
  const PeerSettings s = settings(pop, 0.2, 2.0);
  const std::vector<Vec> initial = uniformVectors(pop, dim, -2.0, 2.0, 1);
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    LoggingProblem udp{std::size_t(dim), s.bound, shiftedEllipsoid};
    const auto log = udp.log;
    pagmo::population p(udp, 0u, seed);
    for (const Vec& x : initial) p.push_back(pagmo::vector_double(x.data(), x.data() + dim));
    const pagmo::algorithm algo =
        a == PeerAlgorithm::Cmaes
            ? pagmo::algorithm{pagmo::cmaes(gens, -1, -1, -1, -1, s.sigma0, 0, 0, false, true,
                                            seed)}
            : pagmo::algorithm{pagmo::xnes(gens, -1, -1, -1, s.sigma0, 0, 0, false, true, seed)};
    algo.evolve(p);
    ASSERT_EQ(log->size(), std::size_t(pop * (gens + 1)));

    PagmoAskTell o(a, s, initial, seed);
    const auto asks = asksOf(o, shiftedEllipsoid, gens + 1);
    for (int g = 0; g <= gens; ++g)
      for (int i = 0; i < pop; ++i)
        ASSERT_TRUE(
            sameBits(asks[std::size_t(g)][std::size_t(i)], (*log)[std::size_t(g * pop + i)]))
            << "generation " << g << " candidate " << i;
  }
}

// pagmo's first evolve starts the distribution at the best initial vector with a per-coordinate
// standard deviation of sigma0 * box width: here 0.05 * 2 = 0.1, from 400 x 8 samples (mean to
// within 4 standard errors, 0.02; standard deviation to within 5%, 4 of its standard errors).
// The initial vectors lie in [-0.5, 0.5], 5 standard deviations inside the box: clamping does
// not show.
TEST(PagmoAskTell, SecondAskIsGaussianAroundTheBestInitialVectorWithSigma0TimesBoxWidth) {
  const int pop = 400, dim = 8;
  const std::vector<Vec> initial = uniformVectors(pop, dim, -0.5, 0.5, 3);
  std::vector<double> values(static_cast<std::size_t>(pop));
  for (int i = 0; i < pop; ++i) values[std::size_t(i)] = -std::abs(i - 123.0);  // best: 123
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    PagmoAskTell o(a, settings(pop, 0.05, 1.0), initial, 9);
    o.tell(values);
    EXPECT_TRUE(sameBits(o.best(), initial[123]));
    Vec mean = Vec::Zero(dim);
    double squares = 0.0;
    for (const Vec& x : o.ask()) {
      mean += x / pop;
      squares += (x - initial[123]).squaredNorm();
    }
    EXPECT_LE((mean - initial[123]).lpNorm<Eigen::Infinity>(), 0.02);
    EXPECT_NEAR(std::sqrt(squares / (pop * dim)), 0.1, 0.005);
  }
}

TEST(PagmoAskTell, SameSeedGivesBitIdenticalAsksAndOtherSeedsDiffer) {
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    PagmoAskTell x = small(a, 5), y = small(a, 5), z = small(a, 6);
    const auto ax = asksOf(x, shiftedEllipsoid, 30), ay = asksOf(y, shiftedEllipsoid, 30),
               az = asksOf(z, shiftedEllipsoid, 30);
    for (std::size_t g = 0; g < ax.size(); ++g) EXPECT_TRUE(sameBits(ax[g], ay[g])) << g;
    EXPECT_TRUE(sameBits(ax[0], az[0]));  // the initial vectors
    EXPECT_FALSE(sameBits(ax[1], az[1]));
    EXPECT_TRUE(sameBits(x.best(), y.best()));
  }
  // CMA-ES (mean + sigma0 * B D z, B = I, D = width I) and xNES (mean + A z, A = width sigma0 I)
  // start from the same distribution and draw z from the same engine and seed: their first
  // sampled generation is the same to the bit. Their updates differ.
  PagmoAskTell c = small(PeerAlgorithm::Cmaes), x = small(PeerAlgorithm::Xnes);
  c.tell(evaluate(c, sphere));
  x.tell(evaluate(x, sphere));
  EXPECT_TRUE(sameBits(c.ask(), x.ask()));
  c.tell(evaluate(c, sphere));
  x.tell(evaluate(x, sphere));
  EXPECT_FALSE(sameBits(c.ask(), x.ask()));
}

// Serialized after k generations (k = 0: before any tell), restored and continued, a run asks
// exactly what the uninterrupted run asks, and a restored state re-serializes to the same bytes.
// Two runs with equal asks need not serialize to the same bytes: pagmo's CMA-ES archives a
// buffer it allocates uninitialised and never uses (cmaes::variation), so that comparison is
// for xNES only.
TEST(PagmoAskTell, SerializeDeserializeContinuesBitForBit) {
  const int total = 25;
  for (PeerAlgorithm a : kBoth) {
    PagmoAskTell reference = small(a);
    const auto expected = asksOf(reference, shiftedEllipsoid, total);
    for (int k : {0, 1, 7}) {
      SCOPED_TRACE(std::string(toString(a)) + " k = " + std::to_string(k));
      PagmoAskTell first = small(a);
      asksOf(first, shiftedEllipsoid, k);
      const std::string bytes = first.serialize();
      PagmoAskTell resumed = PagmoAskTell::deserialize(bytes);
      EXPECT_TRUE(resumed.serialize() == bytes);
      EXPECT_EQ(resumed.generations(), std::uint64_t(k));
      EXPECT_EQ(resumed.algorithm(), a);
      EXPECT_EQ(resumed.dimension(), 3);
      EXPECT_EQ(resumed.settings().population, 6);
      const auto rest = asksOf(resumed, shiftedEllipsoid, total - k);
      for (int g = k; g < total; ++g)
        EXPECT_TRUE(sameBits(rest[std::size_t(g - k)], expected[std::size_t(g)])) << g;
      EXPECT_TRUE(sameBits(resumed.best(), reference.best()));
      EXPECT_EQ(resumed.bestValue(), reference.bestValue());
      if (a == PeerAlgorithm::Xnes) {
        EXPECT_TRUE(resumed.serialize() == reference.serialize());
      }
    }
  }
}

TEST(PagmoAskTell, CopiesContinueIndependentlyAndIdentically) {
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    PagmoAskTell o = small(a);
    asksOf(o, sphere, 4);
    PagmoAskTell copy(o);
    PagmoAskTell assigned = small(a, 99);
    assigned = o;
    const auto from_o = asksOf(o, sphere, 10);
    const auto from_copy = asksOf(copy, sphere, 10);
    const auto from_assigned = asksOf(assigned, sphere, 10);
    for (std::size_t g = 0; g < from_o.size(); ++g) {
      EXPECT_TRUE(sameBits(from_o[g], from_copy[g]));
      EXPECT_TRUE(sameBits(from_o[g], from_assigned[g]));
    }
  }
}

// The envelope's FNV-1a 64, as the header documents it, to forge envelopes around bad payloads.
std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}
std::string envelope(const std::string& payload) {
  std::string out = "CRWLPEER";
  auto put = [&](std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(char((v >> (8 * i)) & 0xffu));
  };
  put(1, 4);
  put(payload.size(), 8);
  out += payload;
  put(fnv1a64(payload), 8);
  return out;
}

TEST(PagmoAskTell, CorruptBytesThrowInvalidArgument) {
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    PagmoAskTell o = small(a);
    asksOf(o, sphere, 3);
    const std::string good = o.serialize();
    const std::string payload = good.substr(20, good.size() - 28);
    ASSERT_TRUE(envelope(payload) == good);  // the layout is as documented
    EXPECT_THROW(PagmoAskTell::deserialize(""), std::invalid_argument);
    EXPECT_THROW(PagmoAskTell::deserialize(good + "x"), std::invalid_argument);
    for (std::size_t n = 0; n < good.size(); ++n)
      EXPECT_THROW(PagmoAskTell::deserialize(good.substr(0, n)), std::invalid_argument) << n;
    for (std::size_t i = 0; i < good.size(); ++i) {
      std::string bad = good;
      bad[i] = char(bad[i] ^ 0x5a);
      EXPECT_THROW(PagmoAskTell::deserialize(bad), std::invalid_argument) << i;
    }
    // a valid envelope around a bad payload: truncations of the archive (each length through
    // its headers and first fields, then every 61st: each is a partial Boost load), garbage, and
    // an archive with bytes after the state
    for (std::size_t n = 0; n < payload.size(); n += n < 1000 ? 1 : 61)
      EXPECT_THROW(PagmoAskTell::deserialize(envelope(payload.substr(0, n))), std::invalid_argument)
          << n;
    std::mt19937_64 rng(4);
    std::string garbage(payload.size(), '\0');
    for (char& c : garbage) c = char(rng() & 0xffu);
    EXPECT_THROW(PagmoAskTell::deserialize(envelope(garbage)), std::invalid_argument);
    EXPECT_THROW(PagmoAskTell::deserialize(envelope(payload + "x")), std::invalid_argument);
    EXPECT_NO_THROW(PagmoAskTell::deserialize(good));
  }
}

TEST(PagmoAskTell, BadSettingsAndInitialVectorsThrow) {
  const auto make = [](PeerAlgorithm a, PeerSettings s, std::vector<Vec> initial) {
    return PagmoAskTell(a, s, std::move(initial), 1);
  };
  const auto vs = [](int n, int dim) { return uniformVectors(n, dim, -1, 1, 2); };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    const int min = minimumPopulation(a);
    EXPECT_NO_THROW(make(a, settings(min, 1.0, 1.0), vs(min, 2)));
    EXPECT_THROW(make(a, settings(min - 1, 0.1, 1.0), vs(min - 1, 2)), std::invalid_argument);
    for (double sigma0 : {0.0, -0.1, 1.0000001, nan, inf})
      EXPECT_THROW(make(a, settings(min, sigma0, 1.0), vs(min, 2)), std::invalid_argument);
    for (double bound : {0.0, -1.0, 4e-7, nan, inf, std::numeric_limits<double>::max()})
      EXPECT_THROW(make(a, settings(min, 0.1, bound), vs(min, 2)), std::invalid_argument);
    EXPECT_THROW(make(a, settings(min, 0.1, 1.0), vs(min + 1, 2)), std::invalid_argument);
    EXPECT_THROW(make(a, settings(min, 0.1, 1.0), vs(min, 0)), std::invalid_argument);
    std::vector<Vec> ragged = vs(min, 2);
    ragged.back() = Vec::Zero(3);
    EXPECT_THROW(make(a, settings(min, 0.1, 1.0), ragged), std::invalid_argument);
    for (double bad : {1.5, -1.0000001, nan, inf}) {
      std::vector<Vec> outside = vs(min, 2);
      outside[1](0) = bad;
      EXPECT_THROW(make(a, settings(min, 0.1, 1.0), outside), std::invalid_argument);
    }
    std::vector<Vec> on_the_box = vs(min, 2);
    on_the_box[0] << -1.0, 1.0;
    EXPECT_NO_THROW(make(a, settings(min, 0.1, 1.0), on_the_box));
  }
  // one parameter: CMA-ES works (it reaches the 1-D optimum), xNES is refused (pagmo quirk)
  EXPECT_THROW(make(PeerAlgorithm::Xnes, settings(4, 0.1, 1.0), vs(4, 1)), std::invalid_argument);
  PagmoAskTell one = make(PeerAlgorithm::Cmaes, settings(5, 0.2, 1.0), vs(5, 1));
  const Objective f = [](const Vec& x) { return -(x(0) - 0.3) * (x(0) - 0.3); };
  for (int g = 0; g < 200; ++g) one.tell(evaluate(one, f));
  EXPECT_NEAR(one.best()(0), 0.3, 1e-5);
}

TEST(PagmoAskTell, BadTellsThrowAndChangeNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    for (int told : {0, 2}) {
      PagmoAskTell o = small(a);
      asksOf(o, sphere, told);
      const std::string before = o.serialize();
      std::vector<double> values = evaluate(o, sphere);
      EXPECT_THROW(o.tell({}), std::invalid_argument);
      EXPECT_THROW(o.tell(std::vector<double>(values.begin(), values.end() - 1)),
                   std::invalid_argument);
      std::vector<double> more = values;
      more.push_back(0.0);
      EXPECT_THROW(o.tell(more), std::invalid_argument);
      for (double bad : {nan, inf, -inf}) {
        std::vector<double> with_bad = values;
        with_bad[3] = bad;
        EXPECT_THROW(o.tell(with_bad), std::invalid_argument);
      }
      EXPECT_TRUE(o.serialize() == before);
      EXPECT_NO_THROW(o.tell(values));
    }
  }
}

TEST(PagmoAskTell, BestBeforeTheFirstTellThrows) {
  for (PeerAlgorithm a : kBoth) {
    PagmoAskTell o = small(a);
    EXPECT_EQ(o.generations(), 0u);
    EXPECT_THROW(o.best(), std::logic_error);
    EXPECT_THROW(o.bestValue(), std::logic_error);
  }
}

// The maximum of value = sum x over the box is its corner (bound, ..., bound): the search
// pushes against the box, with sigma0 = 1 (a standard deviation of twice the box width) at the
// start. Every candidate stays in the box and the best reaches the corner.
TEST(PagmoAskTell, CandidatesStayInTheBox) {
  const double bound = 3.0;
  const Objective f = [](const Vec& x) { return x.sum(); };
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    PagmoAskTell o(a, settings(8, 1.0, bound), uniformVectors(8, 5, -bound, bound, 11), 3);
    for (int g = 0; g < 60; ++g) {
      for (const Vec& x : o.ask()) {
        ASSERT_TRUE((x.array() >= -bound).all() && (x.array() <= bound).all()) << g;
      }
      o.tell(evaluate(o, f));
    }
    EXPECT_GE(o.best().minCoeff(), 0.99 * bound);
  }
}

// best() is the first candidate with the largest value told so far, bit for bit.
TEST(PagmoAskTell, BestIsTheFirstBestToldCandidate) {
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    PagmoAskTell o = small(a);
    double best_value = -std::numeric_limits<double>::infinity();
    Vec best;
    for (int g = 0; g < 40; ++g) {
      // a value rounded to a coarse grid, so that ties happen
      std::vector<double> values = evaluate(o, shiftedEllipsoid);
      for (double& v : values) v = std::round(v);
      for (std::size_t i = 0; i < values.size(); ++i)
        if (values[i] > best_value) {
          best_value = values[i];
          best = o.ask()[i];
        }
      o.tell(values);
      ASSERT_EQ(o.bestValue(), best_value) << g;
      ASSERT_TRUE(sameBits(o.best(), best)) << g;
    }
  }
}

// pagmo's default ftol (1e-6) would cut every generation once the told values are flat (CMA-ES
// before evaluating, xNES before updating); with the settings used the search goes on sampling
// new candidates, and the best stays the first of the equal values.
TEST(PagmoAskTell, FlatValuesDoNotStopTheSearch) {
  for (PeerAlgorithm a : kBoth) {
    SCOPED_TRACE(toString(a));
    PagmoAskTell o = small(a);
    const Vec first = o.ask()[0];
    for (int g = 0; g < 20; ++g) {
      const std::vector<Vec> asked = o.ask();
      o.tell(std::vector<double>(asked.size(), 1.0));
      for (std::size_t i = 0; i < asked.size(); ++i) EXPECT_FALSE(sameBits(o.ask()[i], asked[i]));
    }
    EXPECT_TRUE(sameBits(o.best(), first));
    EXPECT_EQ(o.bestValue(), 1.0);
  }
}

}  // namespace
}  // namespace crawler::peers
