#pragma once
// The `echoloc-sensor/1` file (docs/FORMATS.md): a sonar's model (geometry/sensor_model.h) as
// `echoloc calibrate` writes it and `--sensor-model` reads it. The reader is strict: an unknown
// key, a missing field, a cone outside (0, 180) degrees, a negative noise or a rate outside
// [0, 1] is an InputError of one line, "<source>: <where>: <problem>".
#include <array>
#include <string>
#include <string_view>

#include "geometry/sensor_model.h"

namespace echoloc {

// What a calibration adds to the model in the file (informational; readers keep it).
struct SensorFileInfo {
  std::array<long long, 4> returns{-1, -1, -1, -1};  // per type: returns the fit used; -1: not fitted (the prior)
  std::string source;                                // the log it was fitted on, if any
};

SensorModel parse_sensor_model(std::string_view text, const std::string& source, SensorFileInfo* info = nullptr);
SensorModel read_sensor_model(const std::string& path, SensorFileInfo* info = nullptr);
std::string to_json(const SensorModel& model, const SensorFileInfo& info = {});
void write_sensor_model(const SensorModel& model, const std::string& path, const SensorFileInfo& info = {});

}  // namespace echoloc
