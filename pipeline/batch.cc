#include "pipeline/batch.h"

#include <chrono>

#include "data/observations.h"
#include "geometry/errors.h"
#include "pipeline/result_json.h"

namespace echoloc {

std::vector<SegmentSpan> segment_spans(int frames, int window, int stride) {
  if (window < 1 || stride < 1) throw ConfigError("window and stride must be at least 1");
  if (window > frames)
    throw ConfigError("window " + std::to_string(window) + " exceeds the log's " + std::to_string(frames) + " frames");
  std::vector<SegmentSpan> spans;
  spans.reserve((frames - window) / stride + 1);
  // Counted, not stepped, so that last + stride never overflows.
  for (int k = 0, n = (frames - window) / stride + 1; k < n; ++k)
    spans.push_back({window - 1 + k * stride - window + 1, window - 1 + k * stride});
  return spans;
}

BatchLine batch_line(const SegmentRelocator& relocator, const FeatureMap& map, const SonarLog& log,
                     const SegmentSpan& span) {
  const std::vector<Observation> obs = observations(log, span.first, span.last);
  const auto started = std::chrono::steady_clock::now();
  const RelocationResult result = relocator.relocate(obs);
  BatchLine line;
  line.elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  line.solutions = static_cast<int>(result.solutions.size());
  line.json = result_json(span.first, span.last, result, line.elapsed_ms, map, obs).dump();
  return line;
}

}  // namespace echoloc
