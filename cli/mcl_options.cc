#include "cli/mcl_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "data/sensor_file.h"

namespace echoloc {
namespace po = boost::program_options;

po::options_description MclOptions::describe() {
  po::options_description d("Monte Carlo localization (--method mcl or both) options");
  MotionNoise& n = c_.motion;
  // clang-format off
  d.add_options()
      ("particles", po::value(&c_.particles)->default_value(c_.particles), "M: particles (with --mcl-kld: the most)")
      ("mcl-alpha1", po::value(&n.rot_rot)->default_value(n.rot_rot), "motion noise: rotation variance per rotation^2 (Table 5.6)")
      ("mcl-alpha2", po::value(&n.rot_trans)->default_value(n.rot_trans), "motion noise: rotation variance (rad^2) per metre^2 driven")
      ("mcl-alpha3", po::value(&n.trans_trans)->default_value(n.trans_trans), "motion noise: translation variance per translation^2")
      ("mcl-alpha4", po::value(&n.trans_rot)->default_value(n.trans_rot), "motion noise: translation variance (m^2) per rad^2 turned")
      ("mcl-z-hit", po::value(&c_.z_hit)->default_value(c_.z_hit), "beam model weight of the Gaussian hit (Eq. 6.12; the four sum to 1)")
      ("mcl-z-short", po::value(&c_.z_short)->default_value(c_.z_short), "beam model weight of short readings")
      ("mcl-z-max", po::value(&c_.z_max)->default_value(c_.z_max), "beam model weight of no echo")
      ("mcl-z-rand", po::value(&c_.z_rand)->default_value(c_.z_rand), "beam model weight of random readings")
      ("mcl-sigma", po::value(&c_.sigma_hit)->default_value(c_.sigma_hit), "metres: hit sigma at zero range")
      ("mcl-sigma-per-metre", po::value(&c_.sigma_hit_per_metre)->default_value(c_.sigma_hit_per_metre), "hit sigma grows by this much per metre of expected range")
      ("mcl-lambda-short", po::value(&c_.lambda_short)->default_value(c_.lambda_short), "1/m: decay of the short component")
      ("mcl-likelihood-exponent", po::value(&c_.likelihood_exponent)->default_value(c_.likelihood_exponent), "scales each frame's log-likelihood (1: independent beams; < 1 tempers)")
      ("mcl-beta-deg", po::value(&beta_deg_)->default_value(beta_deg_), "degrees: one visibility cone of the expected range for every type (0: the sensor model's, --sensor-model)")
      ("mcl-beta-plane-deg", po::value(&plane_deg_)->default_value(plane_deg_), "degrees: cone for planes (0: as above)")
      ("mcl-beta-corner-deg", po::value(&corner_deg_)->default_value(corner_deg_), "degrees: cone for corners (0: as above)")
      ("mcl-beta-edge-deg", po::value(&edge_deg_)->default_value(edge_deg_), "degrees: cone for edges (0: as above)")
      ("mcl-beta-cylinder-deg", po::value(&cylinder_deg_)->default_value(cylinder_deg_), "degrees: cone for cylinders (0: as above)")
      ("mcl-cell", po::value(&c_.table_cell)->default_value(c_.table_cell), "metres: expected-range table resolution")
      ("mcl-heading-bins", po::value(&c_.table_heading_bins)->default_value(c_.table_heading_bins), "expected-range table: sensor heading bins")
      ("mcl-robot-radius", po::value(&c_.robot_radius)->default_value(c_.robot_radius), "metres: particles keep this clear of walls")
      ("mcl-resample-threshold", po::value(&c_.resample_threshold)->default_value(c_.resample_threshold), "resample when N_eff < this x M (1: every frame)")
      ("mcl-kld", po::bool_switch(&c_.kld), "KLD-sampling: adapt the number of particles (Table 8.4)")
      ("mcl-kld-epsilon", po::value(&c_.kld_epsilon)->default_value(c_.kld_epsilon), "KLD bound on the K-L error")
      ("mcl-kld-z", po::value(&c_.kld_z)->default_value(c_.kld_z), "KLD: upper standard normal quantile (2.326: 99 %)")
      ("mcl-kld-min", po::value(&c_.kld_min_particles)->default_value(c_.kld_min_particles), "KLD: fewest particles")
      ("mcl-kld-bin-xy", po::value(&c_.kld_bin_xy)->default_value(c_.kld_bin_xy), "KLD histogram bin, metres")
      ("mcl-kld-bin-theta-deg", po::value(&kld_bin_theta_deg_)->default_value(kld_bin_theta_deg_), "KLD histogram bin, degrees")
      ("mcl-cluster-xy", po::value(&c_.cluster_xy)->default_value(c_.cluster_xy), "metres: particle cluster cell")
      ("mcl-cluster-theta-deg", po::value(&cluster_theta_deg_)->default_value(cluster_theta_deg_), "degrees: particle cluster cell")
      ("mcl-max-solutions", po::value(&c_.max_solutions)->default_value(c_.max_solutions), "report at most this many clusters")
      ("mcl-min-cluster-weight", po::value(&c_.min_cluster_weight)->default_value(c_.min_cluster_weight), "drop clusters with a smaller share of the particles")
      ("mcl-seed", po::value(&c_.seed)->default_value(c_.seed), "random seed (with each segment's frames)")
      ("mcl-threads", po::value(&c_.threads)->default_value(c_.threads), "threads weighting particles");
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

}  // namespace echoloc
