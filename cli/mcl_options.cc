#include "cli/mcl_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cli/defaults.h"
#include "data/sensor_file.h"

namespace echoloc {
namespace po = boost::program_options;

po::options_description MclOptions::describe() {
  po::options_description d("Monte Carlo localization (--method mcl or both) options");
  MotionNoise& n = c_.motion;
  // clang-format off
  d.add_options()
      ("particles", defaulted(&c_.particles), "M: particles (with --mcl-kld: the most)")
      ("mcl-alpha1", defaulted(&n.rot_rot), "motion noise: rotation variance per rotation^2 (Table 5.6)")
      ("mcl-alpha2", defaulted(&n.rot_trans), "motion noise: rotation variance (rad^2) per metre^2 driven")
      ("mcl-alpha3", defaulted(&n.trans_trans), "motion noise: translation variance per translation^2")
      ("mcl-alpha4", defaulted(&n.trans_rot), "motion noise: translation variance (m^2) per rad^2 turned")
      ("mcl-z-hit", defaulted(&c_.z_hit), "beam model weight of the Gaussian hit (Eq. 6.12; the four sum to 1)")
      ("mcl-z-short", defaulted(&c_.z_short), "beam model weight of short readings")
      ("mcl-z-max", defaulted(&c_.z_max), "beam model weight of no echo")
      ("mcl-z-rand", defaulted(&c_.z_rand), "beam model weight of random readings")
      ("mcl-range-sigma", defaulted(&c_.sigma_hit), "metres: hit sigma at zero range")
      ("mcl-range-sigma-per-metre", defaulted(&c_.sigma_hit_per_metre),
       "hit sigma grows by this much per metre of expected range")
      ("mcl-lambda-short", defaulted(&c_.lambda_short), "1/m: decay of the short component")
      ("mcl-likelihood-exponent", defaulted(&c_.likelihood_exponent),
       "scales each frame's log-likelihood (1: independent beams; < 1 tempers)")
      ("mcl-beta-deg", defaulted(&beta_deg_), "degrees: one visibility cone of the expected range for every type (0: the sensor model's, --sensor-model)")
      ("mcl-beta-plane-deg", defaulted(&plane_deg_), "degrees: cone for planes (0: as above)")
      ("mcl-beta-corner-deg", defaulted(&corner_deg_), "degrees: cone for corners (0: as above)")
      ("mcl-beta-edge-deg", defaulted(&edge_deg_), "degrees: cone for edges (0: as above)")
      ("mcl-beta-cylinder-deg", defaulted(&cylinder_deg_), "degrees: cone for cylinders (0: as above)")
      ("mcl-cell", defaulted(&c_.table_cell), "metres: expected-range table resolution")
      ("mcl-heading-bins", defaulted(&c_.table_heading_bins), "expected-range table: sensor heading bins")
      ("mcl-robot-radius", defaulted(&c_.robot_radius), "metres: particles keep this clear of walls")
      ("mcl-resample-threshold", defaulted(&c_.resample_threshold), "resample when N_eff < this x M (1: every frame)")
      ("mcl-kld", po::bool_switch(&c_.kld), "KLD-sampling: adapt the number of particles (Table 8.4)")
      ("mcl-kld-epsilon", defaulted(&c_.kld_epsilon), "KLD bound on the K-L error")
      ("mcl-kld-z", defaulted(&c_.kld_z), "KLD: upper standard normal quantile (2.326: 99 %)")
      ("mcl-kld-min", defaulted(&c_.kld_min_particles), "KLD: fewest particles")
      ("mcl-kld-bin-xy", defaulted(&c_.kld_bin_xy), "KLD histogram bin, metres")
      ("mcl-kld-bin-theta-deg", defaulted(&kld_bin_theta_deg_), "KLD histogram bin, degrees")
      ("mcl-cluster-xy", defaulted(&c_.cluster_xy), "metres: particle cluster cell")
      ("mcl-cluster-theta-deg", defaulted(&cluster_theta_deg_), "degrees: particle cluster cell")
      ("mcl-max-solutions", defaulted(&c_.max_solutions), "report at most this many clusters")
      ("mcl-min-cluster-weight", defaulted(&c_.min_cluster_weight),
       "drop clusters with a smaller share of the particles")
      ("mcl-seed", defaulted(&c_.seed), "random seed (with each segment's frames)")
      ("mcl-threads", defaulted(&c_.threads), "threads weighting particles");
  // clang-format on
  return d;
}

MclConfig MclOptions::config(const po::variables_map& vm, const SonarLog& log) const {
  constexpr double deg = std::numbers::pi / 180.0;
  MclConfig c = c_;
  // The sensor model the search reads (--sensor-model), then any cone given here.
  if (vm.count("sensor-model")) c.sensor = read_sensor_model(vm["sensor-model"].as<std::string>());
  if (beta_deg_ > 0.0) c.sensor = SensorModel::single(beta_deg_ * deg);
  const double cones[] = {plane_deg_, corner_deg_, edge_deg_, cylinder_deg_};
  for (int t = 0; t < 4; ++t)
    if (cones[t] > 0.0) c.sensor.types[t].cone = cones[t] * deg;
  c.kld_bin_theta = kld_bin_theta_deg_ * deg;
  c.cluster_theta = cluster_theta_deg_ * deg;
  c.min_range = vm.count("min-range") ? vm["min-range"].as<double>() : log.min_range;
  c.max_range = vm.count("max-range") ? vm["max-range"].as<double>() : log.max_range;
  c.validate();
  return c;
}

std::string method_of(const boost::program_options::variables_map& vm) {
  const std::string method = vm["method"].as<std::string>();
  if (method != "search" && method != "mcl" && method != "both")
    throw UsageError("--method must be search, mcl or both, not '" + method + "'");
  return method;
}

}  // namespace echoloc
