#pragma once
// `echoloc calibrate`: the sonar's model (geometry/sensor_model.h) estimated from a log whose
// true poses are known, by matching each return at its true pose.
//
// Per frame with truth and per sensor, the mapped targets geometrically visible from the
// sensor (reflecting side, on the segment, unoccluded, in range) within `search_half` of its
// axis are the candidates, nearest first. The return, if any, is matched to the candidate whose
// predicted range is closest, within the search gate. Then, per target type:
//  - cone: each candidate is an event (its offset |theta_t - theta_s| from the axis, heard or
//    not). Walking the candidates nearest first, a candidate inside the current cone of its
//    type, or the one matched, ends the walk (the receiver stops at the first echo: farther
//    ones are masked); one outside is silent and the walk goes on. The half cone is the step
//    that fits the events best, p(heard | offset) = d inside and e outside (maximum
//    likelihood over the steps between observed offsets); three rounds, starting from the prior;
//  - detection: d, the heard share of the events inside the fitted cone;
//  - range noise (all types): sigma(R) = sigma0 + k R by maximum likelihood on the residuals
//    R - R_hat of matches inside their cones, trimmed at 4 sigma and refitted (the trimmed
//    tail re-counted as outliers);
//  - outlier rate: the share of returns matched to no target inside its cone within the gate.
// A type is fitted only if asked for and present: fewer than `min_returns` matched returns of
// a fitted type is an InputError, as is a log without truth.
#include <array>
#include <vector>

#include "data/sonar_log.h"
#include "geometry/scene.h"
#include "geometry/sensor_model.h"

namespace echoloc {

struct CalibrationConfig {
  SensorModel prior;                                // the start, and what types not fitted keep
  std::array<bool, 4> fit{true, true, true, true};  // by TargetType: fit this type (if the map has it)
  int min_returns = 30;                             // fewest matched returns to fit a type's cone (>= 2)
  double search_half = 60.0 * SensorModel::kDeg;    // candidates within this of the axis (radians, (0, pi/2])
  double search_gate = 0.30;                        // metres: a return matches within this of a prediction ...
  double search_gate_per_metre = 0.05;              // ... plus this much per metre of range
  double min_range = 0.0, max_range = 10.0;         // metres; the CLI takes them from the log
  void validate() const;
};

struct TypeCalibration {
  bool fitted = false;    // false: the prior kept (not asked for, or not in the map)
  long long returns = 0;  // returns matched to targets of this type inside the fitted cone
  long long events = 0;   // candidates the cone fit saw
  double cone = 0.0;      // fitted full cone, radians
  double detection = 0.0;
  double spread = 0.0;  // rms range residual of this type's matches (metres)
};

struct Calibration {
  SensorModel model;
  std::array<TypeCalibration, 4> types;  // by TargetType
  long long returns = 0;                 // all returns within the range limits, at frames with truth
  long long matched = 0;                 // of which matched inside a cone within the gate
  long long residuals = 0;               // used by the noise fit
  int frames = 0;                        // frames with truth
};

// Throws InputError if no frame has truth, a fitted type has too few returns, or too few
// residuals fit the noise; ConfigError for a bad config.
Calibration calibrate(const Scene& scene, const SonarLog& log, const CalibrationConfig& config);

}  // namespace echoloc
