#include "pipeline/result_json.h"

#include <cmath>

namespace echoloc {
namespace {

nlohmann::json id_json(const FeatureId& id) {
  if (const auto* i = std::get_if<std::int64_t>(&id)) return *i;
  if (const auto* s = std::get_if<std::string>(&id)) return *s;
  return nullptr;
}

double rounded(double v, double scale) { return std::round(v * scale) / scale; }

}  // namespace

nlohmann::json result_json(int first, int last, const RelocationResult& result, double elapsed_ms,
                           const FeatureMap& map, std::span<const Observation> observations) {
  nlohmann::json solutions = nlohmann::json::array();
  for (const Solution& s : result.solutions) {
    nlohmann::json matched = nlohmann::json::array();
    for (const Match& m : s.assignment) {
      nlohmann::json j{{"feature", m.target}, {"residual", rounded(m.residual, 1e6)}};
      if (m.observation < static_cast<int>(observations.size())) {
        const Observation& o = observations[m.observation];
        j["frame"] = o.frame;
        j["sensor"] = o.sensor_index;
      } else {
        j["local_feature"] = m.observation;
      }
      if (m.target < static_cast<int>(map.features.size()) &&
          !std::holds_alternative<std::monostate>(map.features[m.target].id))
        j["feature_id"] = id_json(map.features[m.target].id);
      matched.push_back(std::move(j));
    }
    nlohmann::json solution{{"x", rounded(s.pose.x, 1e6)},         {"y", rounded(s.pose.y, 1e6)},
                            {"theta", rounded(s.pose.theta, 1e6)}, {"matches", s.matches},
                            {"rms", rounded(s.rms, 1e6)},          {"cluster_size", s.cluster_size},
                            {"matched", std::move(matched)}};
    if (!s.trajectory.empty()) {
      nlohmann::json keyframes = nlohmann::json::array();
      for (const KeyframePose& k : s.trajectory)
        keyframes.push_back({{"travelled", rounded(k.travelled, 1e6)},
                             {"x", rounded(k.pose.x, 1e6)},
                             {"y", rounded(k.pose.y, 1e6)},
                             {"theta", rounded(k.pose.theta, 1e6)}});
      solution["trajectory"] = std::move(keyframes);
    }
    solutions.push_back(std::move(solution));
  }
  const SearchStats& st = result.stats;
  nlohmann::json out{{"first", first},
                     {"last", last},
                     {"solutions", std::move(solutions)},
                     {"elapsed_ms", rounded(elapsed_ms, 1e3)},
                     {"complete", result.complete},
                     {"stats",
                      {{"pairings", st.pairings},
                       {"constraint_passed", st.constraint_passed},
                       {"trial_poses", st.trial_poses},
                       {"feasible_poses", st.feasible_poses},
                       {"refined", st.refined}}}};
  if (result.ambiguous) out["ambiguous"] = true;
  return out;
}

}  // namespace echoloc
