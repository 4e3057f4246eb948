#pragma once
// The sonar's own model, one definition read by every step that needs the sensor: how wide a
// cone each type of target is heard over (Eq. 3.2 per type), how often a visible target is
// heard, how noisy a range is (sigma = sigma0 + k R) and how many returns come from nothing in
// the map (outliers: multi-bounce, crosstalk, clutter).
//
// Relocation's steps 1-2 test Eq. 3.2 with the cone of the target's type, step 3 gates Eq. 3.3
// with the noise (relocation/config.h: gate), refinement weighs ranges by 1 / sigma(R) and
// bearings by the spread of a bearing uniform over the type's cone; local mapping, alignment
// and the MCL baseline read the same cones and noise. The defaults (SensorModel::polaroid())
// are the Polaroid 6500 ring of the realistic simulator (data/simulator.h), sources in
// docs/sensor-model.md; SensorModel::single(beta) is the thesis's one cone for every type
// (beta = 50 deg, Cheng section 3.1), kept for comparison. `echoloc calibrate` fits one from a
// log with truth (relocation/calibrate.h); the `echoloc-sensor/1` file is data/sensor_file.h.
#include <array>
#include <numbers>

#include "geometry/target.h"

namespace echoloc {

// How one target type answers a ping.
struct TypeResponse {
  double cone = 30.0 * std::numbers::pi / 180.0;  // full visibility cone, radians (Eq. 3.2); (0, pi)
  double detection = 0.95;                        // probability a visible target of this type is heard; [0, 1]
};

struct SensorModel {
  static constexpr double kDeg = std::numbers::pi / 180.0;

  // Indexed by TargetType: plane, corner, edge, cylinder.
  std::array<TypeResponse, 4> types{TypeResponse{30.0 * kDeg, 0.95}, TypeResponse{40.0 * kDeg, 0.95},
                                    TypeResponse{15.0 * kDeg, 0.665}, TypeResponse{30.0 * kDeg, 0.95}};
  double sigma0 = 0.01;           // metres: range noise standard deviation at zero range (> 0)
  double sigma_per_metre = 0.01;  // k: sigma grows by this much per metre of range (>= 0)
  double outlier_rate = 0.10;     // share of returns that no mapped target explains; [0, 1)

  const TypeResponse& response(TargetType t) const { return types[static_cast<int>(t)]; }
  TypeResponse& response(TargetType t) { return types[static_cast<int>(t)]; }
  double cone(TargetType t) const { return response(t).cone; }
  double half_cone(TargetType t) const { return 0.5 * response(t).cone; }
  double sigma(double range) const { return sigma0 + sigma_per_metre * range; }  // metres
  double widest_cone() const;                                                    // over all types
  double widest_point_cone() const;                                              // over corners, edges and cylinders
  bool single_cone() const;                                                      // every type has the same cone

  // The defaults above: plane 30 deg, corner 40, edge 15, cylinder 30; heard 95 % of the time
  // (edges 66.5 %: 5 % drop-out and 30 % misses); 1 cm + 1 % of range; 10 % outliers.
  static SensorModel polaroid() { return {}; }
  // The thesis's single visibility angle for every type (its noise as polaroid()).
  static SensorModel single(double beta);

  // Throws ConfigError naming the field if a value is outside its domain.
  void validate() const;
};

}  // namespace echoloc
