// PagmoAskTell: an ask/tell interface over pagmo2's (2.18) CMA-ES and xNES, for maximisation.
//
// pagmo's algorithms are callback-driven: evolve() calls the problem's fitness itself. This
// class turns them around by replay. For every generation pagmo's evolve runs twice with gen = 1
// and memory = true on a problem that answers from a script:
//   1. on copies of the algorithm and population, with a problem that records the decision
//      vectors it is asked for and answers a placeholder: the recorded vectors are the next ask();
//   2. in tell(), on (copies of) the real algorithm and population, with a problem that answers
//      the told values in the asked order and checks that each vector it is asked for is
//      bit-identical to the recorded one (std::logic_error otherwise: the replay assumption
//      broke). The result replaces the real state only when the whole generation succeeded, so
//      tell() either completes or changes nothing.
// This is exact because, in one pagmo 2.18 generation of either algorithm, no random draw and no
// sampled vector depends on a fitness value of that generation: CMA-ES samples all lambda
// vectors and then evaluates them; xNES evaluates each right after sampling it, but only
// updates its distribution after the last one. Neither reads this generation's fitness values
// but to update (and for its ftol stop, which is set never to fire). The replay is checked
// against pagmo's own callback-driven evolve(gen = N) in the tests: the same vectors, bit for
// bit, when lambda * dim is even (with an odd count pagmo's evolve-local normal distribution
// drops a spare draw at the end of each gen = 1 call, so the run differs from a gen = N one, but
// is as valid and as deterministic).
//
// Generation 0 is `initial` (given by the caller, not sampled). Its told values form pagmo's
// population, and the first evolve sets the search distribution from it: mean = the best
// initial vector, per-coordinate standard deviation = sigma0 * (box width) = sigma0 * 2 * bound
// (CMA-ES: sigma = sigma0, C = diag(width^2); xNES: A = diag(sigma0 * width)). Every later
// generation has `population` candidates sampled by pagmo and clamped into the box.
//
// Values are maximised (pagmo minimises fitness = -value); NaN and infinite values are refused.
// Deterministic: the same algorithm, settings, initial vectors, seed and told values give
// bit-identical asks. pagmo seeds with 32 bits: the 64-bit seed is folded (low ^ high word),
// so two seeds with the same fold give the same run.
//
// Not thread-safe: use one object per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace crawler::peers {

enum class PeerAlgorithm { Cmaes, Xnes };
const char* toString(PeerAlgorithm a);                      // "cmaes", "xnes"
PeerAlgorithm parsePeerAlgorithm(const std::string& name);  // throws std::invalid_argument

struct PeerSettings {
  // lambda, candidates per generation: >= minimumPopulation(). 14 is CMA-ES's usual default
  // for 30 parameters (defaultPopulation(30)); pagmo itself has no default, it uses the size
  // of the population it is given.
  int population = 14;
  // initial step size as a fraction of the box width, in (0, 1]: the first sampled generation
  // has a per-coordinate standard deviation of sigma0 * 2 * bound (2 with these defaults, the
  // naive GA's init_stddev).
  double sigma0 = 0.1;
  // the search box is [-bound, bound]^dim; bound >= 5e-7 (pagmo floors the box width at 1e-6
  // when it scales the initial steps), finite.
  double bound = 10.0;
};

// The smallest population pagmo 2.18's evolve accepts: CMA-ES 5, xNES 4 (its message says 5,
// its check is < 4).
int minimumPopulation(PeerAlgorithm a);
// Hansen's default lambda for `dim` parameters, 4 + floor(3 ln dim), at least
// minimumPopulation(a).
int defaultPopulation(PeerAlgorithm a, int dim);

class PagmoAskTell {
 public:
  // `initial` is the first ask: settings.population vectors of one dimension (>= 1; xNES: >= 2,
  // because pagmo 2.18's xNES with memory skips its initialisation when dim == 1), finite and
  // inside the box. They are not clamped: a vector outside the box is refused, so that ask()
  // returns exactly `initial`. Throws std::invalid_argument on bad settings or vectors.
  PagmoAskTell(PeerAlgorithm algorithm, PeerSettings settings, std::vector<Eigen::VectorXd> initial,
               std::uint64_t seed);
  PagmoAskTell(const PagmoAskTell& other);
  PagmoAskTell& operator=(const PagmoAskTell& other);
  // A moved-from object may only be assigned to or destroyed.
  PagmoAskTell(PagmoAskTell&&) noexcept;
  PagmoAskTell& operator=(PagmoAskTell&&) noexcept;
  ~PagmoAskTell();

  // The candidates whose values the next tell() takes, settings().population of them, each
  // inside the box. Computed by the previous tell() (or the constructor), so calling ask() any
  // number of times returns the same vectors.
  const std::vector<Eigen::VectorXd>& ask() const;
  // values[i] is the value (larger = better) of ask()[i]. Throws std::invalid_argument on a
  // wrong count or a NaN / infinite value, std::logic_error if pagmo broke the replay; in every
  // case nothing changes.
  void tell(const std::vector<double>& values);

  // The best candidate told so far and its value: pagmo's population champion, which keeps the
  // best individual ever evaluated even though neither algorithm is elitist (the current
  // distribution mean may be worse). A tie keeps the earlier candidate. Throws std::logic_error
  // before the first tell().
  Eigen::VectorXd best() const;
  double bestValue() const;
  // Number of completed tell() calls (generation 0 is the initial vectors).
  std::uint64_t generations() const;

  PeerAlgorithm algorithm() const;
  const PeerSettings& settings() const;
  int dimension() const;

  // The full state (pagmo's algorithm with its distribution and random engine, the population,
  // the pending ask) as bytes: a restored object continues bit for bit as the original would.
  // Layout: magic "CRWLPEER" (8 bytes), format version (u32), payload size (u64), payload (a
  // Boost binary archive), FNV-1a 64 checksum of the payload (u64); integers little-endian.
  // The archive is for the same build of pagmo and Boost on the same platform, not portable.
  // Equal states need not give equal bytes: pagmo's CMA-ES archives a buffer it allocates
  // uninitialised and never reads (cmaes::variation). Compare states by their asks.
  std::string serialize() const;
  // Throws std::invalid_argument on anything that is not such bytes: a bad header, size or
  // checksum (every truncation and every single-byte change is caught before the archive is
  // read), a payload that does not start as this build's archives do, an archive that does not
  // load, or a state that fails the constructor's checks. The checksum guards against
  // accidents, not against forgery: bytes crafted with a valid checksum and archive header can
  // still make Boost allocate what a length field in them says before failing.
  static PagmoAskTell deserialize(const std::string& bytes);

 private:
  struct State;
  explicit PagmoAskTell(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

}  // namespace crawler::peers
