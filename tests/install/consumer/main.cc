// Relocates frame 0 of a log in a map through the installed echoloc package and prints how many
// solutions it found: `consumer MAP LOG`.
#include <iostream>
#include <vector>

#include "data/observations.h"
#include "data/sonar_log.h"
#include "geometry/errors.h"
#include "maps/feature_map.h"
#include "pipeline/segment_relocation.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: consumer MAP LOG\n";
    return 2;
  }
  try {
    const echoloc::FeatureMap map = echoloc::read_map(argv[1]);
    const echoloc::SonarLog log = echoloc::read_log(argv[2]);
    echoloc::RelocationConfig config;
    config.min_range = log.min_range;
    config.max_range = log.max_range;
    const echoloc::SegmentRelocator relocator(map, config);
    const std::vector<echoloc::Observation> obs = echoloc::observations(log, 0, 0);
    const echoloc::RelocationResult result = relocator.relocate(obs);
    std::cout << result.solutions.size() << " solutions from " << obs.size() << " returns\n";
  } catch (const echoloc::Error& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
