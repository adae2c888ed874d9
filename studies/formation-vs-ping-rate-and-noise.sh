#!/usr/bin/env bash
# Formation error against the sonar's ping rate and its range and bearing
# noise, on the thesis mission with the realistic sonar (thesis-sonar).
#
# A grid: ping rate 0.5, 1, 2, 4 Hz and the fastest the range allows (0 =
# 2R/c, 6.8 Hz at 110 m) x bearing noise 0.25 to 2 degrees in 4 steps x range
# noise 0.05, 0.1, 0.3 m; 8 seeds per point (different noise and clutter).
#
# Results: out/study-ping-noise/ (runs.csv, runs.parquet, plots/). Rerun to
# resume an interrupted sweep.
set -euo pipefail
shoal=${SHOAL:-shoal}

"$shoal" sweep thesis-sonar --out out/study-ping-noise \
    --vary vehicles.follower.sonar.ping_rate_hz=0.5,1,2,4,0 \
    --vary vehicles.follower.sonar.bearing_sigma_deg=0.25:2:4 \
    --vary vehicles.follower.sonar.range_sigma_m=0.05,0.1,0.3 \
    --seeds 8 \
    --plot-metric followers.follower.after_convergence.range_rms_error_m \
    --plot-metric followers.follower.after_convergence.bearing_rms_error_deg \
    --plot-metric followers.follower.sonar.range_est_rms_error_m \
    --plot-metric followers.follower.sonar.time_in_state.coasting_s
