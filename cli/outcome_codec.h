#pragma once
// A segment's evaluation outcome (evaluation/evaluate.h) as bytes and back, bit for bit, so
// that `evaluate` can carry outcomes from the ranks of an MPI job to rank 0 (cli/distribute.h)
// and summarize exactly what one process would. Internal to cli/; both ends are the same
// binary, so the layout is this build's (native byte order, no versioning).
#include <string>
#include <string_view>

#include "evaluation/evaluate.h"

namespace echoloc {

std::string encode_outcome(const SegmentOutcome& o);
// Error on bytes encode_outcome did not write (short or trailing).
SegmentOutcome decode_outcome(std::string_view bytes);

}  // namespace echoloc
