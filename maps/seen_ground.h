#pragma once
// The ground a laser log saw (`echoloc map extract --carmen` writes it as the map's free
// space, geometry/ground.h): every beam that returned crosses free cells and ends in the cell
// it hit. A cell is occupied when at least half of the beams that reached it ended there (a
// wall), free when a beam crossed it otherwise (people walking through are crossed far more
// often than they are hit), unknown when no beam reached it. Beams without a return say nothing
// (no range to trust), so the ground ends where the returned beams do.
#include <cstddef>
#include <span>

#include "geometry/ground.h"
#include "maps/scan_lines.h"

namespace echoloc {

struct SeenGroundConfig {
  double cell = 0.10;                    // metres: the laser's own accuracy is a few centimetres
  double margin = 1.0;                   // metres of unknown cells around the points and origins
  std::size_t max_cells = 25'000'000;    // as GridLimits::max_cells; a larger box gets coarser cells
};

// Throws ConfigError for a non-positive cell or a negative margin; an empty Ground if `scans`
// hold no point.
Ground seen_ground(std::span<const ScanPoints> scans, const SeenGroundConfig& config = {});

}  // namespace echoloc
