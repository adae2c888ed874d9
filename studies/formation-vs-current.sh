#!/usr/bin/env bash
# Formation error against ocean current, on the thesis mission.
#
# 1. A grid: current north 0 to 0.4 m/s in 9 steps, east -0.2/0/0.2 m/s.
#    The thesis mission has no random draws yet, so one seed per point.
# 2. Monte Carlo: 1,000 random currents (north and east uniform in +/-0.3 m/s)
#    and commanded ranges (normal, 10 m +/- 2 m).
#
# Results: out/study-current-grid/ and out/study-current-mc/ (runs.csv,
# runs.parquet, plots/). Rerun to resume an interrupted sweep.
set -euo pipefail
shoal=${SHOAL:-shoal}

"$shoal" sweep thesis --out out/study-current-grid \
    --vary current.north=0:0.4:9 --vary current.east=-0.2,0,0.2 \
    --plot-metric followers.follower.after_convergence.range_rms_error_m \
    --plot-metric followers.follower.after_convergence.bearing_rms_error_deg \
    --plot-metric followers.follower.time_to_converge_s \
    --plot-metric end_time_s

"$shoal" sweep thesis --out out/study-current-mc \
    --vary 'current.north=uniform(-0.3,0.3)*1000' \
    --vary 'current.east=uniform(-0.3,0.3)*1000' \
    --vary 'vehicles.follower.follow.range_m=normal(10,2)*1000' \
    --plot-metric followers.follower.after_convergence.range_rms_error_m \
    --plot-metric followers.follower.after_convergence.bearing_rms_error_deg \
    --plot-metric followers.follower.time_to_converge_s \
    --plot-metric followers.follower.after_convergence.range_min_m
