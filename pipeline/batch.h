#pragma once
// The segments of a log that batch and evaluate relocate one by one, and the JSON line batch
// writes for one of them (../FORMATS.md, "Result"). The segment loop lives with its caller
// (cli/distribute.h spreads it over the ranks of an MPI job, or runs it in one process); this
// is what each pass of it does, so both ways write the same bytes.
#include <string>
#include <vector>

#include "data/sonar_log.h"
#include "maps/feature_map.h"
#include "pipeline/segment_relocation.h"

namespace echoloc {

// Frames first..last of a log (inclusive).
struct SegmentSpan {
  int first = 0, last = 0;
};

// The segments of W = window frames whose last frames are W-1, W-1+S, ... (S = stride), every
// one below `frames`: (frames - W) / S + 1 of them. ConfigError for a window or stride below 1
// or a window longer than the log.
std::vector<SegmentSpan> segment_spans(int frames, int window, int stride);

struct BatchLine {
  std::string json;  // the Result object on one line, no newline
  int solutions = 0;
  double elapsed_ms = 0;  // wall-clock time of the relocation (also in the line, rounded to us)
};

// Relocates one segment of `log` and writes its Result line.
BatchLine batch_line(const SegmentRelocator& relocator, const FeatureMap& map, const SonarLog& log,
                     const SegmentSpan& span);

}  // namespace echoloc
