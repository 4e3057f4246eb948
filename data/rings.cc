#include "data/rings.h"

#include <cmath>
#include <numbers>

#include "geometry/errors.h"

namespace echoloc {

std::vector<Pose2> uniform_ring(int count, double radius) {
  std::vector<Pose2> ring;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * std::numbers::pi * i / count;
    ring.push_back({radius * std::cos(a), radius * std::sin(a), wrap_angle(a)});
  }
  return ring;
}

std::vector<Pose2> ring_b21() { return uniform_ring(24, 0.26); }

std::vector<Pose2> ring_nomad() { return uniform_ring(16, 0.23); }

std::vector<Pose2> ring_pioneer() {
  constexpr double d = std::numbers::pi / 180.0;
  // (x, y, bearing in degrees), front 0-7 then rear 8-15, as ARIA lists them.
  const double table[16][3] = {
      {0.069, 0.136, 90},    {0.114, 0.119, 50},     {0.148, 0.078, 30},     {0.166, 0.027, 10},
      {0.166, -0.027, -10},  {0.148, -0.078, -30},   {0.114, -0.119, -50},   {0.069, -0.136, -90},
      {-0.157, -0.136, -90}, {-0.203, -0.119, -130}, {-0.237, -0.078, -150}, {-0.255, -0.027, -170},
      {-0.255, 0.027, 170},  {-0.237, 0.078, 150},   {-0.203, 0.119, 130},   {-0.157, 0.136, 90}};
  std::vector<Pose2> ring;
  for (const auto& s : table) ring.push_back({s[0], s[1], s[2] * d});
  return ring;
}

std::vector<Pose2> ring_by_name(const std::string& name) {
  if (name == "b21") return ring_b21();
  if (name == "pioneer") return ring_pioneer();
  if (name == "nomad") return ring_nomad();
  throw ConfigError("unknown sensor ring '" + name + "' (choose b21, pioneer or nomad)");
}

}  // namespace echoloc
