#pragma once
// Monte Carlo localization (baselines/mcl/mcl.h) over a whole drive, read as a tracked drive
// (pipeline/track.h) so that `echoloc evaluate --track` scores it by the tracker's yardstick:
// at every frame the particle set's heaviest cluster (baselines/mcl/cluster.h) is the filter's
// pose, locked when more than half of the weight lies within the false-lock bound of it (1 m,
// 10 deg) with a spread inside the tracker's sure-pose bound (TrackConfig::lock_sigma), so both
// methods lock by one rule; ambiguous otherwise. (A cluster alone does not do: AMCL's connected
// cells make one cluster of a uniform prior over a small room.) The filter runs once from its
// uniform prior, as AMCL's global localization does, with no smoothing.
#include "baselines/mcl/mcl.h"
#include "data/sonar_log.h"
#include "evaluation/track_score.h"
#include "pipeline/track.h"

namespace echoloc {

// Frames first..last of the log; the clusters are drawn from their own random stream, so the
// filter's run is the one `localize` gives. Throws InputError as MonteCarloLocalizer::localize.
TrackResult track_with_mcl(const MonteCarloLocalizer& mcl, const SonarLog& log, int first, int last);

}  // namespace echoloc
