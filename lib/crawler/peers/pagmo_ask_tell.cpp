#include "crawler/peers/pagmo_ask_tell.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/s11n.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>

namespace crawler::peers::detail {

// The user-defined problem of every population here. Outside an evolve it must never be
// evaluated (Idle); during one it either records the vectors asked for (Record) or answers a
// script of told fitnesses, checking each vector against the recorded one (Replay).
class ScriptedProblem {
 public:
  ScriptedProblem() = default;  // for Boost deserialization
  ScriptedProblem(std::size_t dim, double bound) : dim_(dim), bound_(bound) {}

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    switch (mode_) {
      case Mode::Record:
        xs_.push_back(x);
        return {0.0};  // placeholder: nothing sampled in this generation depends on it
      case Mode::Replay: {
        if (next_ >= xs_.size())
          throw std::logic_error("PagmoAskTell: pagmo evaluated more candidates than it asked for");
        const pagmo::vector_double& want = xs_[next_];
        if (x.size() != want.size() ||
            std::memcmp(x.data(), want.data(), x.size() * sizeof(double)) != 0)
          throw std::logic_error("PagmoAskTell: pagmo evaluated candidate " +
                                 std::to_string(next_) +
                                 " with other bits than it asked for (the replay broke)");
        return {fitness_[next_++]};
      }
      case Mode::Idle:
        break;
    }
    throw std::logic_error("PagmoAskTell: the problem was evaluated outside ask/tell");
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dim_, -bound_), pagmo::vector_double(dim_, bound_)};
  }
  std::string get_name() const { return "crawler::peers scripted problem"; }
  // fitness() mutates the script: one evaluation at a time.
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }

  std::size_t dim() const { return dim_; }
  double bound() const { return bound_; }

  void record() {
    mode_ = Mode::Record;
    xs_.clear();
  }
  void replay(std::vector<pagmo::vector_double> xs, std::vector<double> fitness) {
    mode_ = Mode::Replay;
    xs_ = std::move(xs);
    fitness_ = std::move(fitness);
    next_ = 0;
  }
  // Ends a Record or Replay; returns what Record recorded.
  std::vector<pagmo::vector_double> finish() {
    if (mode_ == Mode::Replay && next_ != xs_.size())
      throw std::logic_error("PagmoAskTell: pagmo evaluated " + std::to_string(next_) + " of " +
                             std::to_string(xs_.size()) + " candidates (it stopped early)");
    mode_ = Mode::Idle;
    fitness_.clear();
    next_ = 0;
    std::vector<pagmo::vector_double> recorded = std::move(xs_);
    xs_.clear();
    return recorded;
  }

  // The script lives only within one evolve, so it is not part of the state.
  // (clang-format would format Boost's `ar & x` like a reference declaration)
  // clang-format off
  template <class Archive>
  void serialize(Archive& ar, unsigned) {
    ar & dim_;
    ar & bound_;
  }
  // clang-format on

 private:
  enum class Mode { Idle, Record, Replay };
  std::size_t dim_ = 0;
  double bound_ = 0.0;
  mutable Mode mode_ = Mode::Idle;
  mutable std::vector<pagmo::vector_double> xs_;
  std::vector<double> fitness_;
  mutable std::size_t next_ = 0;
};

}  // namespace crawler::peers::detail

// Registers the problem with Boost serialization (a population archives its type-erased problem
// by this name).
PAGMO_S11N_PROBLEM_EXPORT(crawler::peers::detail::ScriptedProblem)

namespace crawler::peers {

using detail::ScriptedProblem;

namespace {

constexpr char kMagic[8] = {'C', 'R', 'W', 'L', 'P', 'E', 'E', 'R'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::size_t kHeaderSize = sizeof(kMagic) + 4 + 8;
constexpr std::size_t kTrailerSize = 8;
// pagmo scales initial steps by max(ub - lb, 1e-6): below this bound sigma0 would not be a
// fraction of the box width.
constexpr double kMinBound = 5e-7;

std::uint64_t fnv1a64(const char* data, std::size_t size) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

void putLe(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
std::uint64_t getLe(const std::string& in, std::size_t pos, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= std::uint64_t(static_cast<unsigned char>(in[pos + std::size_t(i)])) << (8 * i);
  return v;
}

// What Boost writes at the start of every binary archive of this build (signature, library
// version, type sizes). A payload must start with it, so that Boost never takes a length from
// bytes that are not its own (a wild string length would be allocated before anything fails).
const std::string& archiveHeader() {
  static const std::string header = [] {
    std::ostringstream os;
    { boost::archive::binary_oarchive ar(os); }
    return os.str();
  }();
  return header;
}

unsigned foldSeed(std::uint64_t seed) {
  return static_cast<unsigned>(seed) ^ static_cast<unsigned>(seed >> 32);
}

std::string fail(const std::string& what) {
  return "PagmoAskTell: " + what;
}

void validate(PeerAlgorithm algorithm, const PeerSettings& s, int dim) {
  if (algorithm != PeerAlgorithm::Cmaes && algorithm != PeerAlgorithm::Xnes)
    throw std::invalid_argument(fail("unknown algorithm"));
  const int min_pop = minimumPopulation(algorithm);
  if (s.population < min_pop)
    throw std::invalid_argument(fail(std::string("population must be >= ") +
                                     std::to_string(min_pop) + " for " + toString(algorithm) +
                                     ", got " + std::to_string(s.population)));
  if (!(s.sigma0 > 0.0 && s.sigma0 <= 1.0))
    throw std::invalid_argument(fail(
        "sigma0 (a fraction of the box width) must be in (0, 1], got " + std::to_string(s.sigma0)));
  // 2 * bound must be finite too: it is the box width pagmo scales the steps by
  if (!(s.bound >= kMinBound && std::isfinite(2.0 * s.bound)))
    throw std::invalid_argument(
        fail("bound must be finite and >= 5e-7 (pagmo floors the box width at 1e-6), got " +
             std::to_string(s.bound)));
  if (dim < 1) throw std::invalid_argument(fail("the vectors must have at least 1 element"));
  if (algorithm == PeerAlgorithm::Xnes && dim < 2)
    throw std::invalid_argument(
        fail("xnes needs at least 2 parameters (pagmo 2.18's xNES with memory never initialises "
             "its distribution from the population when there is 1)"));
}

// Candidates are checked against the box the problem enforces; a NaN fails both comparisons.
void validateCandidates(const std::vector<Eigen::VectorXd>& xs, const PeerSettings& s, int dim) {
  if (xs.size() != std::size_t(s.population))
    throw std::invalid_argument(fail("got " + std::to_string(xs.size()) +
                                     " candidates, population is " + std::to_string(s.population)));
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (xs[i].size() != dim)
      throw std::invalid_argument(fail("candidate " + std::to_string(i) + " has " +
                                       std::to_string(xs[i].size()) +
                                       " elements, candidate 0 has " + std::to_string(dim)));
    if (!((xs[i].array() >= -s.bound).all() && (xs[i].array() <= s.bound).all()))
      throw std::invalid_argument(fail("candidate " + std::to_string(i) +
                                       " is not finite and inside [-bound, bound] (bound " +
                                       std::to_string(s.bound) + ")"));
  }
}

pagmo::algorithm makeAlgorithm(PeerAlgorithm algorithm, const PeerSettings& s, std::uint64_t seed) {
  // gen = 1: one generation per evolve, i.e. per tell. memory = true: the distribution (mean,
  // step size, covariance, evolution paths) carries over between evolve calls; pagmo resets it
  // only at the first call (CMA-ES: when lambda or dim differ from the remembered ones).
  // ftol = xtol = 0: pagmo ends evolve early when |best f - worst f| < ftol or a step's norm is
  // < xtol; neither can be < 0, so a generation is never cut short. (A cut CMA-ES generation
  // returns before evaluating anything, which would break the replay; a cut xNES generation
  // returns after evaluating but before updating, which would silently skip the update, and
  // pagmo's default ftol 1e-6 cuts as soon as the told values are flat.) force_bounds:
  // candidates are clamped into the box.
  // The learning rates (cc, cs, c1, cmu; eta_mu, eta_sigma, eta_b) are pagmo's defaults (-1).
  constexpr double kNever = 0.0;
  const unsigned s32 = foldSeed(seed);
  if (algorithm == PeerAlgorithm::Cmaes)
    return pagmo::algorithm{
        pagmo::cmaes(1u, -1, -1, -1, -1, s.sigma0, kNever, kNever, true, true, s32)};
  return pagmo::algorithm{pagmo::xnes(1u, -1, -1, -1, s.sigma0, kNever, kNever, true, true, s32)};
}

ScriptedProblem& scripted(pagmo::population& pop) {
  return *pop.get_problem().extract<ScriptedProblem>();
}

std::vector<Eigen::VectorXd> toEigen(const std::vector<pagmo::vector_double>& xs) {
  std::vector<Eigen::VectorXd> out;
  out.reserve(xs.size());
  for (const auto& x : xs)
    out.push_back(Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size())));
  return out;
}

pagmo::vector_double toPagmo(const Eigen::VectorXd& x) {
  return pagmo::vector_double(x.data(), x.data() + x.size());
}

}  // namespace

const char* toString(PeerAlgorithm a) {
  switch (a) {
    case PeerAlgorithm::Cmaes:
      return "cmaes";
    case PeerAlgorithm::Xnes:
      return "xnes";
  }
  return "?";
}

PeerAlgorithm parsePeerAlgorithm(const std::string& name) {
  if (name == "cmaes") return PeerAlgorithm::Cmaes;
  if (name == "xnes") return PeerAlgorithm::Xnes;
  throw std::invalid_argument("unknown peer algorithm '" + name + "' (cmaes, xnes)");
}

int minimumPopulation(PeerAlgorithm a) {
  return a == PeerAlgorithm::Cmaes ? 5 : 4;
}

int defaultPopulation(PeerAlgorithm a, int dim) {
  if (dim < 1) throw std::invalid_argument("defaultPopulation: dim must be >= 1");
  const int lambda = 4 + static_cast<int>(std::floor(3.0 * std::log(double(dim))));
  return std::max(lambda, minimumPopulation(a));
}

struct PagmoAskTell::State {
  PeerAlgorithm algorithm = PeerAlgorithm::Cmaes;
  PeerSettings settings;
  int dim = 0;
  std::uint64_t seed = 0;
  std::uint64_t generations = 0;
  pagmo::algorithm algo;
  // empty until the first tell(), then `population` individuals: the last told generation
  pagmo::population pop;
  std::vector<Eigen::VectorXd> asked;

  // The next generation's candidates, by evolving copies of algo and pop with a recording problem.
  std::vector<Eigen::VectorXd> sample() const {
    pagmo::algorithm a = algo;
    pagmo::population p = pop;
    scripted(p).record();
    p = a.evolve(p);
    std::vector<Eigen::VectorXd> xs = toEigen(scripted(p).finish());
    if (xs.size() != std::size_t(settings.population))
      throw std::logic_error(fail("pagmo asked for " + std::to_string(xs.size()) +
                                  " candidates in a generation of " +
                                  std::to_string(settings.population)));
    return xs;
  }

  // clang-format off
  template <class Archive>
  void serialize(Archive& ar, unsigned) {
    ar & algorithm;
    ar & settings.population;
    ar & settings.sigma0;
    ar & settings.bound;
    ar & dim;
    ar & seed;
    ar & generations;
    ar & algo;
    ar & pop;
    std::vector<pagmo::vector_double> asked_raw;
    if constexpr (Archive::is_saving::value)
      for (const auto& x : asked) asked_raw.push_back(toPagmo(x));
    ar & asked_raw;
    if constexpr (Archive::is_loading::value) asked = toEigen(asked_raw);
  }
  // clang-format on
};

PagmoAskTell::PagmoAskTell(PeerAlgorithm algorithm, PeerSettings settings,
                           std::vector<Eigen::VectorXd> initial, std::uint64_t seed) {
  const int dim = initial.empty() ? 0 : int(initial[0].size());
  validate(algorithm, settings, dim);
  validateCandidates(initial, settings, dim);
  auto s = std::make_unique<State>();
  s->algorithm = algorithm;
  s->settings = settings;
  s->dim = dim;
  s->seed = seed;
  s->algo = makeAlgorithm(algorithm, settings, seed);
  s->pop = pagmo::population(ScriptedProblem(std::size_t(dim), settings.bound), 0u, foldSeed(seed));
  s->asked = std::move(initial);
  s_ = std::move(s);
}

PagmoAskTell::PagmoAskTell(std::unique_ptr<State> state) : s_(std::move(state)) {}
PagmoAskTell::PagmoAskTell(const PagmoAskTell& other) : s_(std::make_unique<State>(*other.s_)) {}
PagmoAskTell& PagmoAskTell::operator=(const PagmoAskTell& other) {
  if (this != &other) s_ = std::make_unique<State>(*other.s_);
  return *this;
}
PagmoAskTell::PagmoAskTell(PagmoAskTell&&) noexcept = default;
PagmoAskTell& PagmoAskTell::operator=(PagmoAskTell&&) noexcept = default;
PagmoAskTell::~PagmoAskTell() = default;

const std::vector<Eigen::VectorXd>& PagmoAskTell::ask() const {
  return s_->asked;
}

void PagmoAskTell::tell(const std::vector<double>& values) {
  State& s = *s_;
  if (values.size() != s.asked.size())
    throw std::invalid_argument(fail("tell got " + std::to_string(values.size()) + " values for " +
                                     std::to_string(s.asked.size()) + " candidates"));
  std::vector<double> fitness(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(fail("value " + std::to_string(i) + " is not finite"));
    fitness[i] = -values[i];  // pagmo minimises
  }
  // Work on copies and commit at the end, so a throw leaves the state as it was.
  pagmo::algorithm algo = s.algo;
  pagmo::population pop = s.pop;
  if (s.generations == 0) {
    // Generation 0 is the caller's: its values go straight into the population, and the first
    // evolve (in sample()) starts the distribution at its best vector.
    for (std::size_t i = 0; i < values.size(); ++i)
      pop.push_back(toPagmo(s.asked[i]), pagmo::vector_double{fitness[i]});
  } else {
    std::vector<pagmo::vector_double> xs;
    xs.reserve(s.asked.size());
    for (const auto& x : s.asked) xs.push_back(toPagmo(x));
    scripted(pop).replay(std::move(xs), std::move(fitness));
    pop = algo.evolve(pop);
    scripted(pop).finish();
  }
  State next{s.algorithm,       s.settings,      s.dim,          s.seed,
             s.generations + 1, std::move(algo), std::move(pop), {}};
  next.asked = next.sample();
  s = std::move(next);
}

Eigen::VectorXd PagmoAskTell::best() const {
  if (s_->generations == 0) throw std::logic_error(fail("best() before the first tell()"));
  const pagmo::vector_double x = s_->pop.champion_x();
  return Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size()));
}

double PagmoAskTell::bestValue() const {
  if (s_->generations == 0) throw std::logic_error(fail("bestValue() before the first tell()"));
  return -s_->pop.champion_f()[0];  // negation is exact: the told value, bit for bit
}

std::uint64_t PagmoAskTell::generations() const {
  return s_->generations;
}
PeerAlgorithm PagmoAskTell::algorithm() const {
  return s_->algorithm;
}
const PeerSettings& PagmoAskTell::settings() const {
  return s_->settings;
}
int PagmoAskTell::dimension() const {
  return s_->dim;
}

std::string PagmoAskTell::serialize() const {
  // Binary archive: doubles as their bit patterns; pagmo stores its Mersenne twisters as their
  // standard text state. Both restore exactly.
  std::ostringstream os;
  {
    boost::archive::binary_oarchive ar(os);
    ar << *s_;
  }
  const std::string payload = os.str();
  std::string out(kMagic, sizeof(kMagic));
  putLe(out, kFormatVersion, 4);
  putLe(out, payload.size(), 8);
  out += payload;
  putLe(out, fnv1a64(payload.data(), payload.size()), 8);
  return out;
}

PagmoAskTell PagmoAskTell::deserialize(const std::string& bytes) {
  if (bytes.size() < kHeaderSize + kTrailerSize ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw std::invalid_argument(fail("not a serialized PagmoAskTell (bad header)"));
  const std::uint64_t version = getLe(bytes, sizeof(kMagic), 4);
  if (version != kFormatVersion)
    throw std::invalid_argument(fail("format version " + std::to_string(version) +
                                     ", this build reads " + std::to_string(kFormatVersion)));
  const std::uint64_t size = getLe(bytes, sizeof(kMagic) + 4, 8);
  if (size != bytes.size() - kHeaderSize - kTrailerSize)
    throw std::invalid_argument(fail("the payload size does not match (truncated or extended)"));
  const char* payload = bytes.data() + kHeaderSize;
  if (fnv1a64(payload, std::size_t(size)) != getLe(bytes, kHeaderSize + std::size_t(size), 8))
    throw std::invalid_argument(fail("checksum mismatch (corrupt bytes)"));

  if (size < archiveHeader().size() ||
      std::memcmp(payload, archiveHeader().data(), archiveHeader().size()) != 0)
    throw std::invalid_argument(fail("the payload is not an archive of this build"));

  auto s = std::make_unique<State>();
  try {
    std::istringstream is(std::string(payload, std::size_t(size)));
    boost::archive::binary_iarchive ar(is);
    ar >> *s;
    if (is.peek() != std::char_traits<char>::eof())
      throw std::invalid_argument("bytes after the state");
  } catch (const std::exception& e) {
    // Boost's archive_exception, bad_alloc from a wild length, pagmo's own checks: all mean
    // these bytes are not a state this build wrote.
    throw std::invalid_argument(fail(std::string("the archive does not load: ") + e.what()));
  }
  validate(s->algorithm, s->settings, s->dim);
  validateCandidates(s->asked, s->settings, s->dim);
  const bool right_algorithm =
      s->algorithm == PeerAlgorithm::Cmaes ? s->algo.is<pagmo::cmaes>() : s->algo.is<pagmo::xnes>();
  const ScriptedProblem* problem = s->pop.get_problem().extract<ScriptedProblem>();
  const std::size_t pop_size = s->generations == 0 ? 0 : std::size_t(s->settings.population);
  if (!right_algorithm || problem == nullptr || problem->dim() != std::size_t(s->dim) ||
      problem->bound() != s->settings.bound || s->pop.size() != pop_size)
    throw std::invalid_argument(fail("inconsistent state"));
  return PagmoAskTell(std::move(s));
}

}  // namespace crawler::peers
