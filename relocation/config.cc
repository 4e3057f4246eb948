#include "relocation/config.h"

#include <cmath>
#include <string>

#include "geometry/errors.h"

namespace echoloc {
namespace {

void require(bool ok, const char* field, const std::string& domain) {
  if (!ok) throw ConfigError(std::string(field) + " must be " + domain);
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

double RelocationConfig::bearing_sigma_for(TargetType t) const {
  return bearing_sigma > 0.0 ? bearing_sigma : sensor.cone(t) / std::sqrt(12.0);
}

void RelocationConfig::validate() const {
  sensor.validate();
  require(finite(range_tolerance) && range_tolerance >= 0.0, "range_tolerance (r_e)",
          "zero (from the noise model) or a positive number of metres");
  require(finite(gate_sigmas) && gate_sigmas > 0.0, "gate_sigmas", "positive");
  require(min_matches >= 2, "min_matches (N)", "at least 2");
  require(delta >= 0, "delta", "zero or more");
  require(finite(cluster_xy) && cluster_xy > 0.0, "cluster_xy (x_e, y_e)", "a positive number of metres");
  require(finite(cluster_theta) && cluster_theta > 0.0 && cluster_theta <= std::numbers::pi, "cluster_theta (theta_e)",
          "between 0 and 180 degrees");
  require(finite(min_range) && min_range >= 0.0, "min_range", "zero or more metres");
  require(finite(max_range) && max_range > min_range && max_range <= 1000.0, "max_range",
          "above min_range and at most 1000 m");
  require(finite(bearing_sigma) && bearing_sigma >= 0.0, "bearing_sigma", "zero (from the cones) or a positive angle");
  require(finite(angle_sigma) && angle_sigma > 0.0, "angle_sigma", "a positive angle");
  require(finite(loss_scale) && loss_scale > 0.0, "loss_scale", "positive");
  require(refine_rounds >= 1 && refine_rounds <= 100, "refine_rounds", "between 1 and 100");
  require(max_solutions >= 0, "max_solutions", "zero (all) or more");
  require(finite(deadline_ms) && deadline_ms >= 0.0, "deadline_ms", "zero (none) or more milliseconds");
  require(threads >= 0 && threads <= 1024, "threads", "zero (all cores) to 1024");
}

}  // namespace echoloc
