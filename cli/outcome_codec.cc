#include "cli/outcome_codec.h"

#include <cstring>
#include <type_traits>

#include "geometry/errors.h"

namespace echoloc {
namespace {

// A field added to one of these structs must be added to the codec below too. (Sizes catch most
// additions, not all: a bool can fill padding, as RelocationResult::ambiguous did.)
static_assert(sizeof(Match) == 16, "Match changed: update cli/outcome_codec.cc");
static_assert(sizeof(KeyframePose) == 32, "KeyframePose changed: update cli/outcome_codec.cc");
static_assert(sizeof(Solution) == 48 + sizeof(std::vector<Match>) + sizeof(std::vector<KeyframePose>),
              "Solution changed: update cli/outcome_codec.cc");
static_assert(sizeof(SearchStats) == 40, "SearchStats changed: update cli/outcome_codec.cc");
static_assert(sizeof(RelocationResult) == sizeof(std::vector<Solution>) + 8 + sizeof(SearchStats),
              "RelocationResult changed: update cli/outcome_codec.cc");
static_assert(sizeof(SegmentOutcome) == 16 + 32 + 8 + sizeof(RelocationResult),
              "SegmentOutcome changed: update cli/outcome_codec.cc");

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  std::string bytes;
};

class Reader {
 public:
  explicit Reader(std::string_view b) : b_(b) {}
  template <class T>
  T get() {
    T v;
    if (b_.size() < sizeof v) throw Error("segment outcome: truncated message");
    std::memcpy(&v, b_.data(), sizeof v);
    b_.remove_prefix(sizeof v);
    return v;
  }
  std::size_t count(std::size_t element_bytes) {
    const auto n = get<std::uint64_t>();
    if (n > b_.size() / element_bytes) throw Error("segment outcome: bad count");
    return n;
  }
  bool done() const { return b_.empty(); }

 private:
  std::string_view b_;
};

}  // namespace

std::string encode_outcome(const SegmentOutcome& o) {
  Writer w;
  w.put(o.first), w.put(o.last), w.put(o.solutions), w.put(o.correct_rank);
  w.put(o.position_error), w.put(o.heading_error), w.put(o.elapsed_ms), w.put(o.cpu_ms);
  w.put(o.complete), w.put(o.one_place), w.put(o.one_place_wrong);
  const RelocationResult& r = o.result;
  w.put(r.complete);
  w.put(r.ambiguous);
  w.put(r.stats);
  w.put(std::uint64_t(r.solutions.size()));
  for (const Solution& s : r.solutions) {
    w.put(s.pose.x), w.put(s.pose.y), w.put(s.pose.theta), w.put(s.matches), w.put(s.rms), w.put(s.cluster_size);
    w.put(std::uint64_t(s.assignment.size()));
    for (const Match& m : s.assignment) w.put(m);
    w.put(std::uint64_t(s.trajectory.size()));
    for (const KeyframePose& k : s.trajectory) w.put(k);
  }
  return std::move(w.bytes);
}

SegmentOutcome decode_outcome(std::string_view bytes) {
  Reader r(bytes);
  SegmentOutcome o;
  o.first = r.get<int>(), o.last = r.get<int>(), o.solutions = r.get<int>(), o.correct_rank = r.get<int>();
  o.position_error = r.get<double>(), o.heading_error = r.get<double>();
  o.elapsed_ms = r.get<double>(), o.cpu_ms = r.get<double>();
  o.complete = r.get<bool>(), o.one_place = r.get<bool>(), o.one_place_wrong = r.get<bool>();
  o.result.complete = r.get<bool>();
  o.result.ambiguous = r.get<bool>();
  o.result.stats = r.get<SearchStats>();
  o.result.solutions.resize(r.count(56));  // the bytes of a solution without matches or keyframes
  for (Solution& s : o.result.solutions) {
    s.pose.x = r.get<double>(), s.pose.y = r.get<double>(), s.pose.theta = r.get<double>();
    s.matches = r.get<int>(), s.rms = r.get<double>(), s.cluster_size = r.get<int>();
    s.assignment.resize(r.count(sizeof(Match)));
    for (Match& m : s.assignment) m = r.get<Match>();
    s.trajectory.resize(r.count(sizeof(KeyframePose)));
    for (KeyframePose& k : s.trajectory) k = r.get<KeyframePose>();
  }
  if (!r.done()) throw Error("segment outcome: trailing bytes");
  return o;
}

}  // namespace echoloc
