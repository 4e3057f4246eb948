#include "geometry/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/errors.h"

namespace echoloc {

double SensorModel::widest_cone() const {
  double w = 0.0;
  for (const TypeResponse& r : types) w = std::max(w, r.cone);
  return w;
}

double SensorModel::widest_point_cone() const {
  return std::max({cone(TargetType::Corner), cone(TargetType::Edge), cone(TargetType::Cylinder)});
}

bool SensorModel::single_cone() const {
  return std::all_of(types.begin(), types.end(), [&](const TypeResponse& r) { return r.cone == types[0].cone; });
}

SensorModel SensorModel::single(double beta) {
  SensorModel m;
  for (TypeResponse& r : m.types) r.cone = beta;
  return m;
}

void SensorModel::validate() const {
  for (TargetType t : {TargetType::Plane, TargetType::Corner, TargetType::Edge, TargetType::Cylinder}) {
    const TypeResponse& r = response(t);
    const std::string name = std::string("sensor model: ") + to_string(t);
    if (!(std::isfinite(r.cone) && r.cone > 0.0 && r.cone < std::numbers::pi))
      throw ConfigError(name + " cone must be between 0 and 180 degrees");
    if (!(r.detection >= 0.0 && r.detection <= 1.0)) throw ConfigError(name + " detection must be between 0 and 1");
  }
  if (!(std::isfinite(sigma0) && sigma0 > 0.0))
    throw ConfigError("sensor model: sigma0 must be a positive number of metres");
  if (!(std::isfinite(sigma_per_metre) && sigma_per_metre >= 0.0 && sigma_per_metre < 1.0))
    throw ConfigError("sensor model: sigma_per_metre must be in [0, 1)");
  if (!(outlier_rate >= 0.0 && outlier_rate < 1.0)) throw ConfigError("sensor model: outlier_rate must be in [0, 1)");
}

}  // namespace echoloc
