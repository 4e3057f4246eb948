#include "local_mapping/config.h"

#include <cmath>
#include <string>

#include "geometry/errors.h"

namespace echoloc {

void LocalMapConfig::validate() const {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw ConfigError(std::string("local map: ") + what);
  };
  const auto finite = [](double v) { return std::isfinite(v); };
  require(finite(beta) && beta > 0.0 && beta < std::numbers::pi, "beta must be in (0, pi) radians");
  require(finite(point_beta) && point_beta >= 0.0 && point_beta < std::numbers::pi,
          "point_beta must be 0 (beta) or in (0, pi) radians");
  require(finite(range_tolerance) && range_tolerance > 0.0, "range_tolerance must be > 0 (metres)");
  require(finite(range_tolerance_per_metre) && range_tolerance_per_metre >= 0.0,
          "range_tolerance_per_metre must be >= 0");
  require(finite(drift_per_metre) && drift_per_metre >= 0.0, "drift_per_metre must be >= 0");
  require(finite(max_range) && max_range > 0.0, "max_range must be > 0 (metres)");
  require(finite(min_pair_baseline) && min_pair_baseline > 0.0, "min_pair_baseline must be > 0 (metres)");
  require(finite(max_pair_baseline) && max_pair_baseline > min_pair_baseline,
          "max_pair_baseline must exceed min_pair_baseline");
  require(min_support >= 3, "min_support must be >= 3 (two returns cannot tell a plane from a point)");
  require(finite(min_view_baseline) && min_view_baseline > 0.0, "min_view_baseline must be > 0 (metres)");
  require(finite(max_normalized_rms) && max_normalized_rms > 0.0 && max_normalized_rms <= 1.0,
          "max_normalized_rms must be in (0, 1]");
  require(finite(max_plane_gap) && max_plane_gap > 0.0, "max_plane_gap must be > 0 (metres)");
  require(finite(min_cylinder_view_angle) && min_cylinder_view_angle > 0.0, "min_cylinder_view_angle must be > 0");
  require(finite(min_cylinder_radius) && min_cylinder_radius > 0.0 && finite(max_cylinder_radius) &&
              max_cylinder_radius > min_cylinder_radius,
          "cylinder radii must satisfy 0 < min_cylinder_radius < max_cylinder_radius");
}

}  // namespace echoloc
