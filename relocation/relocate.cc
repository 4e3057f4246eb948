#include "relocation/relocate.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_set>
#include <utility>

#include "geometry/errors.h"
#include "relocation/cluster.h"
#include "relocation/deadline.h"
#include "relocation/matching.h"
#include "relocation/refine.h"

namespace echoloc {
namespace {

// Returns beyond the pigeonhole bound still used to generate poses (see relocate()).
constexpr std::size_t kSpareGenerators = 2;

// Maps with fewer target faces search a pair of returns in less time than waking the threads
// takes, so their tree is searched on one.
constexpr int kParallelFaces = 256;

// The echoes reordered so that any first few are spread around the ring (bit-reversed index
// order): pairs of the first returns then look in different directions and fix a pose well.
std::vector<Echo> spread(std::vector<Echo> echoes) {
  std::size_t bits = 0;
  while ((std::size_t{1} << bits) < echoes.size()) ++bits;
  auto reversed = [&](std::size_t k) {
    std::size_t r = 0;
    for (std::size_t b = 0; b < bits; ++b) r |= ((k >> b) & 1) << (bits - 1 - b);
    return r;
  };
  std::vector<std::pair<std::size_t, Echo>> keyed;
  for (std::size_t k = 0; k < echoes.size(); ++k) keyed.emplace_back(reversed(k), echoes[k]);
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t k = 0; k < echoes.size(); ++k) echoes[k] = keyed[k].second;
  return echoes;
}

// The echoes of each frame, the last frame first, each spread round the ring; those heard as
// a wall or a point (`heard`, if given) before those heard as Any, which pair with every face.
std::vector<std::vector<Echo>> by_frame(const std::vector<Echo>& echoes, std::span<const Observation> obs,
                                        std::span<const Relocator::TreeOptions::Heard> heard) {
  std::map<int, std::vector<Echo>, std::greater<>> groups;
  for (const Echo& e : echoes) groups[obs[e.observation].frame].push_back(e);
  std::vector<std::vector<Echo>> out;
  for (auto& [frame, group] : groups) {
    out.push_back(spread(std::move(group)));
    if (!heard.empty())
      std::stable_partition(out.back().begin(), out.back().end(),
                            [&](const Echo& e) { return heard[e.observation] != Relocator::TreeOptions::Heard::Any; });
  }
  return out;
}

// `threads` resolved: 0 means every core.
int thread_count(int threads) {
  return threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Runs batches f(0) .. f(n - 1) on `threads` threads (the caller's among them), each index
// taken once, the same threads for every batch: the search hands it one batch per pair of
// returns, too many and too short to start threads for each.
class WorkerPool {
 public:
  explicit WorkerPool(int threads) {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this] { serve(); });
  }
  ~WorkerPool() {
    {
      const std::lock_guard lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    for (std::jthread& w : workers_) w.join();  // before the mutex and conditions go
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void run(std::size_t n, const std::function<void(std::size_t)>& f) {
    {
      const std::lock_guard lock(mutex_);
      batch_ = &f;
      size_ = n;
      next_ = 0;
      busy_ = workers_.size();
      ++round_;
    }
    wake_.notify_all();
    work();
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return busy_ == 0; });
    if (failed_) std::rethrow_exception(std::exchange(failed_, nullptr));  // the first, on the caller's thread
  }

 private:
  void work() {
    try {
      for (std::size_t k; (k = next_++) < size_;) (*batch_)(k);
    } catch (...) {
      next_ = size_;  // the others stop after their current item
      const std::lock_guard lock(mutex_);
      if (!failed_) failed_ = std::current_exception();
    }
  }
  void serve() {
    for (std::uint64_t seen = 0;;) {
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return quit_ || round_ != seen; });
        if (quit_) return;
        seen = round_;
      }
      work();
      const std::lock_guard lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* batch_ = nullptr;
  std::size_t size_ = 0, busy_ = 0;
  std::atomic<std::size_t> next_{0};
  std::uint64_t round_ = 0;
  bool quit_ = false;
  std::exception_ptr failed_;
  std::vector<std::jthread> workers_;  // last: started after, and stopped before, the rest
};

std::uint64_t assignment_key(std::vector<Match> matches) {
  std::sort(matches.begin(), matches.end(), [](const Match& a, const Match& b) {
    return a.observation != b.observation ? a.observation < b.observation : a.target < b.target;
  });
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over (observation, target)
  for (const Match& m : matches)
    for (int v : {m.observation, m.target}) {
      h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(v));
      h *= 1099511628211ull;
    }
  return h;
}

}  // namespace

Relocator::Relocator(Scene scene, const RelocationConfig& config)
    : scene_(std::move(scene)), config_(config), faces_(make_faces(scene_)) {
  config_.validate();
  // Two returns of one frame are at most 2 max_range + sensor spacing apart: only faces that
  // close can be paired (the distance binary constraint, precomputed per map).
  reach_ = 2.0 * config_.max_range + config_.max_sensor_spacing + 2.0 * config_.max_gate();
  faces_of_.resize(scene_.targets().size());
  for (int f = 0; f < static_cast<int>(faces_.size()); ++f) faces_of_[faces_[f].target].push_back(f);
  neighbours_.resize(faces_.size());
  built_ = std::make_unique<std::once_flag[]>(faces_.size());
  clearance_.resize(faces_.size());
  cleared_ = std::make_unique<std::once_flag[]>(faces_.size());
}

float Relocator::clearance(int f) const {
  std::call_once(cleared_[f], [&] {
    const double clearance = face_clearance(scene_, faces_[f], config_.max_range + config_.max_gate());
    float rounded = static_cast<float>(clearance);
    if (rounded < clearance) rounded = std::nextafter(rounded, std::numeric_limits<float>::infinity());
    clearance_[f] = rounded;
  });
  return clearance_[f];
}

const Relocator::Neighbours& Relocator::neighbours(int f) const {
  std::call_once(built_[f], [&] {
    clearance(f);
    const Target& t = scene_.targets()[faces_[f].target];
    Eigen::AlignedBox2d box(t.a);
    box.extend(t.type == TargetType::Plane ? t.b : t.a);
    box.min().array() -= reach_ + t.radius;
    box.max().array() += reach_ + t.radius;
    std::vector<int> near;
    scene_.query(box, near);
    Neighbours& list = neighbours_[f];
    for (int target : near)
      for (int g : faces_of_[target]) {
        if (g == f && faces_[f].is_plane()) continue;  // one face twice: parallel lines, no pose
        const double d = face_distance(faces_[f], faces_[g]);
        if (d <= reach_) {
          list.emplace_back(static_cast<float>(d), g);
          clearance(g);  // computed before the list is published (call_once orders the writes)
        }
      }
    std::sort(list.begin(), list.end());
  });
  return neighbours_[f];
}

Relocator::Clock::time_point Relocator::deadline(Clock::time_point start) const {
  return deadline_after(start, config_.deadline_ms);
}

void Relocator::build_index() const {
  for (int f = 0; f < static_cast<int>(faces_.size()); ++f) neighbours(f);
}

// The state of one search: the echoes, the running solution set of Algorithm 1 and the
// refinements done so far.
struct Relocator::Search {
  Search(const Relocator& r, std::span<const Observation> observations, int delta,
         std::span<const TreeOptions::Heard> heard = {}, const TreeOptions::Rival* rival = nullptr)
      : relocator(r),
        config(r.config_),
        frames(by_frame(make_echoes(observations, config), observations, heard)),
        matcher(r.scene_, config),
        solutions(rival ? rival->at_least : config.min_matches, delta),
        rival(rival) {
    for (const auto& f : frames) echoes.insert(echoes.end(), f.begin(), f.end());
  }

  // Steps 3-4 from a pose and the matches (and heading interval) it already has.
  void match_and_refine(Pose2 robot, HeadingInterval h, std::vector<Match> matches) {
    // Step 3: matching of additional range values.
    if (!matcher.match_remaining(robot, echoes, h, matches, solutions.needed())) return;
    refine(robot, h, std::move(matches));
  }

  // Step 4 for a pose whose step 3 is done: `matches` are what match_remaining left, for any
  // N it was given (N only stops it early), so below the current N nothing is refined.
  void refine(Pose2 robot, const HeadingInterval& h, std::vector<Match> matches) {
    if (static_cast<int>(matches.size()) < solutions.needed()) return;
    // Step 4: least squares over all matches, then re-match at the refined pose until stable.
    robot.theta = wrap_angle(robot.theta + matcher.trial_heading_offset(robot, echoes, matches, h));
    Refined refined{robot, 0.0};
    for (int round = 0; round < config.refine_rounds; ++round) {
      if (!refined_assignments.insert(assignment_key(matches)).second) return;  // done before
      ++result.stats.refined;
      refined = refine_pose(relocator.scene_, echoes, matches, refined.pose, config);
      // Re-matching keeps the headings all the matches' cones allow (Eq. 3.2). When no one
      // heading satisfies them all (hundreds of returns of a segment whose old frames carry
      // odometry heading error; cones are not sharp), the refined heading itself: each return's
      // cone is then checked at it. (An unbounded interval here let the first few re-matches
      // pick the heading: a pose 4 cm from the truth explaining 593 of 785 returns re-matched
      // 62 and diverged.)
      HeadingInterval h2 = matcher.heading_interval(refined.pose, echoes, matches);
      if (h2.empty()) h2 = HeadingInterval{0.0, 0.0};
      std::vector<Match> rematched;
      matcher.match_remaining(refined.pose, echoes, h2, rematched, 0);
      if (assignment_key(rematched) == assignment_key(matches)) break;
      matches = std::move(rematched);
      if (static_cast<int>(matches.size()) < solutions.needed()) return;
    }
    // Pruning: a refined pose off the map's free ground is no place the robot can be (a seed or
    // a trial pose that refinement carried through a wall).
    if (!relocator.scene_.ground().holds(refined.pose.translation())) return;
    // A rival search keeps only poses elsewhere than the one it rivals.
    if (rival && std::hypot(refined.pose.x - rival->pose.x, refined.pose.y - rival->pose.y) <= rival->radius &&
        std::abs(wrap_angle(refined.pose.theta - rival->pose.theta)) <= rival->heading)
      return;
    Solution s;
    s.pose = refined.pose;
    s.matches = static_cast<int>(matches.size());
    s.rms = refined.rms;
    s.assignment = std::move(matches);
    solutions.add(std::move(s));
  }

  // Step 5: clustering of computed locations, ranking.
  RelocationResult finish() {
    result.solutions = cluster_and_rank(solutions.take(), config);
    return std::move(result);
  }

  const Relocator& relocator;
  const RelocationConfig& config;
  const std::vector<std::vector<Echo>> frames;  // the echoes of each frame, last frame first
  std::vector<Echo> echoes;                     // all of them, matched in step 3 in this order
  const Matcher matcher;
  SolutionSet solutions;
  std::unordered_set<std::uint64_t> refined_assignments;
  RelocationResult result;
  const TreeOptions::Rival* const rival;  // a rival search's place to avoid, or none
};

RelocationResult Relocator::verify(std::span<const Observation> observations, std::span<const Pose2> poses,
                                   double heading_tolerance) const {
  Verified verified;
  return verify(observations, poses, heading_tolerance, verified);
}

RelocationResult Relocator::verify(std::span<const Observation> observations, std::span<const Pose2> poses,
                                   double heading_tolerance, Verified& verified) const {
  // Each pose is matched and refined on its own (its own refinement cache, N at its initial
  // value), so the poses split over threads; their solutions then enter one solution set in
  // pose order. The result is the same for any thread count.
  const std::size_t known = verified.solutions.size();
  if (known > poses.size()) throw InputError("verify: more poses verified before than given");
  const std::size_t fresh = poses.size() - known;
  const Search shared(*this, observations, config_.delta);
  verified.solutions.resize(poses.size());
  std::vector<SearchStats> stats(fresh);
  WorkerPool pool(std::clamp<int>(static_cast<int>(fresh), 1, thread_count(config_.threads)));
  pool.run(fresh, [&](std::size_t k) {
    Search search(shared);
    search.match_and_refine(poses[known + k], HeadingInterval{-heading_tolerance, heading_tolerance}, {});
    verified.solutions[known + k] = search.solutions.take();
    stats[k] = search.result.stats;
  });
  Search merged(shared);
  for (const std::vector<Solution>& found : verified.solutions)
    for (const Solution& s : found) merged.solutions.add(s);
  for (const SearchStats& s : stats) merged.result.stats += s;
  merged.result.stats.trial_poses += static_cast<long long>(fresh);
  return merged.finish();
}

RelocationResult Relocator::relocate(std::span<const Observation> observations) const {
  return relocate(observations, TreeOptions{});
}

RelocationResult Relocator::relocate(std::span<const Observation> observations, const TreeOptions& options) const {
  if (options.delta && *options.delta < 0) throw ConfigError("delta must be zero or more");
  if (options.generators < 0 || options.generators == 1) throw ConfigError("generators must be 0 or at least 2");
  if (!options.heard.empty() && options.heard.size() != observations.size())
    throw InputError("what the returns heard is given for " + std::to_string(options.heard.size()) + " returns, not " +
                     std::to_string(observations.size()));
  if (options.rival && !(options.rival->radius >= 0.0 && options.rival->heading >= 0.0 && options.rival->at_least >= 3))
    throw ConfigError("a rival search's radius and heading must be zero or more, and it needs three matches at least");
  const Clock::time_point until = std::min(options.until, deadline(Clock::now()));
  Search search(*this, observations, options.delta.value_or(config_.delta), options.heard,
                options.rival ? &*options.rival : nullptr);
  const auto& frames = search.frames;
  const auto& echoes = search.echoes;
  SolutionSet& solutions = search.solutions;
  RelocationResult& result = search.result;

  // The pairing index reaches only as far as two sensors of one frame can be apart.
  for (const std::vector<Echo>& frame : frames)
    for (std::size_t i = 0; i < frame.size(); ++i)
      for (std::size_t j = i + 1; j < frame.size(); ++j)
        if (const double d = (frame[i].s - frame[j].s).norm(); d > config_.max_sensor_spacing + 1e-9)
          throw InputError("two sensors of one frame are " + std::to_string(d) +
                           " m apart, more than max_sensor_spacing (" + std::to_string(config_.max_sensor_spacing) +
                           " m)");
  // Steps 3-4 for the seeds: their solutions bound the tree from the start.
  for (const Pose2& seed : options.seeds)
    search.match_and_refine(seed, HeadingInterval{-options.heading_tolerance, options.heading_tolerance}, {});

  // Step 1: every pair of returns with every pair of targets, pruned by binary constraints.
  // The two returns of a pairing come from one frame (one scan: any two), the last frame first.
  // Two pigeonhole bounds keep this exhaustive while N rises (Algorithm 1, lines 45-48):
  //  - a solution explains at least N of the m returns, so it misses at most m - N, and any
  //    m - N + 2 returns of a frame that hold two of its own generate it: pairs among the first
  //    m - N + 2 returns of each frame (plus spares, against ill-conditioned pairs) suffice;
  //  - a solution not found in the k frames searched has at most one match in each, so at most
  //    k + (returns in the frames left) matches: once that is below N, the search is over.
  // options.generators caps the first bound: fewer pairs, no longer exhaustive.
  //
  // With several threads, once a solution has set N, a pair of returns' faces are split into
  // blocks searched at once, steps 1-3 against N as it stands when the pair starts; step 4 then
  // takes their poses in search order against N as the search raises it. Step 3 with a smaller
  // N leaves the same matches (N only stops it early), so the result is the one-thread
  // search's, bit for bit.
  std::atomic<bool> late{false};
  // Steps 1-2 for the returns e1, e2 and the faces [p0, p1): each trial pose feasible for its
  // pairings goes to step3(robot, h, matches), in search order.
  const auto pair_faces = [&](const EchoPair& pair, int p0, int p1, SearchStats& stats, long long& since_clock,
                              const auto& step3) {
    const Echo &e1 = pair.e1, &e2 = pair.e2;
    // A return heard as a wall pairs with plane faces only, one heard as a point with the others.
    using Heard = TreeOptions::Heard;
    const auto heard = [&](const Echo& e) { return options.heard.empty() ? Heard::Any : options.heard[e.observation]; };
    const Heard h1 = heard(e1), h2 = heard(e2);
    const auto allowed = [](Heard h, const Face& f) { return h == Heard::Any || (h == Heard::Plane) == f.is_plane(); };
    const double reach = e1.range + e2.range + (e1.s - e2.s).norm() + e1.gate + e2.gate;
    // Unary constraint: a face blocked nearer than the range minus r_e cannot have made it.
    const double r1 = e1.range - e1.gate, r2 = e2.range - e2.gate;
    for (int p = p0; p < p1 && !late.load(std::memory_order_relaxed); ++p) {
      if (!allowed(h1, faces_[p])) continue;
      const Neighbours& near = neighbours(p);
      if (r1 > clearance_[p]) continue;
      for (const auto& [distance, q] : near) {
        if (distance > reach) break;
        if (!allowed(h2, faces_[q])) continue;
        ++stats.pairings;
        if (r2 > clearance_[q] || !binary_constraints(pair, faces_[p], faces_[q], config_)) continue;
        ++stats.constraint_passed;
        TrialPose trials[2];
        const int n = generate_locations(pair, faces_[p], faces_[q], config_, trials);
        for (int t = 0; t < n; ++t) {
          ++stats.trial_poses;
          // Step 2: removal of infeasible trial positions.
          HeadingInterval h;
          std::vector<Match> matches;
          if (!search.matcher.feasible(PlacedPose(trials[t]), e1, faces_[p].target, e2, faces_[q].target, h, matches))
            continue;
          ++stats.feasible_poses;
          step3(Pose2{trials[t].position.x(), trials[t].position.y(), trials[t].theta()}, h, std::move(matches));
        }
      }
      if (until != Clock::time_point::max() && (since_clock += near.size()) > 4096) {
        since_clock = 0;
        if (Clock::now() > until) late = true;
      }
    }
  };
  const int faces = static_cast<int>(faces_.size());
  const int threads = faces >= kParallelFaces ? std::min(thread_count(config_.threads), faces) : 1;
  std::optional<WorkerPool> pool;  // started on first use: most scans that end early never need it
  struct Feasible {
    Pose2 robot;
    HeadingInterval h;
    std::vector<Match> matches;
  };
  struct Block {
    std::vector<Feasible> found;
    SearchStats stats;
  };
  std::vector<Block> blocks;
  long long since_clock = 0;  // neighbours visited since the clock was last read
  const auto search_pair = [&](const Echo& e1, const Echo& e2) {
    const EchoPair pair(e1, e2, config_);
    // Until a solution sets N, N rises while a pair is searched, and blocks searched at once
    // would all match against the N the pair started with: the first pairs of a corridor scan
    // at N = 6 cost 1.5x the one-thread search's CPU. (A rival search's N is set from the start.)
    if (threads == 1 || (solutions.empty() && !options.rival)) {
      pair_faces(pair, 0, faces, result.stats, since_clock,
                 [&](const Pose2& robot, const HeadingInterval& h, std::vector<Match> m) {
                   search.match_and_refine(robot, h, std::move(m));
                 });
      return;
    }
    if (!pool) pool.emplace(threads);
    const int needed = solutions.needed();
    blocks.assign(static_cast<std::size_t>(std::min(faces, 8 * threads)), Block{});
    pool->run(blocks.size(), [&](std::size_t b) {
      const auto share = [&](std::size_t k) {
        return static_cast<int>(static_cast<long long>(faces) * k / blocks.size());
      };
      Block& block = blocks[b];
      long long clock = 4096;  // every block reads the clock once at least
      pair_faces(pair, share(b), share(b + 1), block.stats, clock,
                 [&](const Pose2& robot, HeadingInterval h, std::vector<Match> m) {
                   // Step 3: matching of additional range values.
                   if (search.matcher.match_remaining(robot, echoes, h, m, needed))
                     block.found.push_back({robot, h, std::move(m)});
                 });
    });
    for (Block& block : blocks) {
      result.stats += block.stats;
      for (Feasible& f : block.found) search.refine(f.robot, f.h, std::move(f.matches));
    }
  };

  // A rival search ends at its first rival; a search ends incomplete at its deadline.
  const auto searching = [&] { return result.complete && !(options.rival && !solutions.empty()); };
  std::size_t unsearched = echoes.size();
  for (std::size_t k = 0; k < frames.size() && searching(); ++k) {
    if (k + unsearched < static_cast<std::size_t>(solutions.needed())) break;
    const std::vector<Echo>& frame = frames[k];
    unsearched -= frame.size();
    const auto generators = [&] {
      const std::size_t missed = echoes.size() - std::min<std::size_t>(echoes.size(), solutions.needed());
      const std::size_t bound = std::min(frame.size(), missed + 2 + kSpareGenerators);
      return options.generators > 0 ? std::min<std::size_t>(bound, options.generators) : bound;
    };
    for (std::size_t i = 0; i + 1 < generators() && searching(); ++i) {
      for (std::size_t j = i + 1; j < generators() && searching(); ++j) {
        search_pair(frame[i], frame[j]);
        if (late) result.complete = false;
      }
    }
  }
  return search.finish();
}

}  // namespace echoloc
