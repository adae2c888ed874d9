#!/usr/bin/env bash
# How often the follower loses its leader against the clutter rate, on the
# thesis mission with the realistic sonar and a narrow 30 degree fan (so turns
# take the leader out of view and the tracker must find it again among the
# false echoes).
#
# A grid: 0 to 20 false detections per ping in 6 steps, 16 seeds per point.
# "Time without a track" is followers.follower.sonar.time_in_state.lost_s plus
# .searching_s; false_associations counts echoes the tracker took for the leader.
#
# Results: out/study-clutter/ (runs.csv, runs.parquet, plots/). Rerun to resume.
set -euo pipefail
shoal=${SHOAL:-shoal}

"$shoal" sweep thesis-sonar --out out/study-clutter \
    --set vehicles.follower.sonar.fov_deg=30 \
    --vary vehicles.follower.sonar.clutter_per_ping=0:20:6 \
    --seeds 16 \
    --plot-metric followers.follower.sonar.time_in_state.lost_s \
    --plot-metric followers.follower.sonar.time_in_state.searching_s \
    --plot-metric followers.follower.sonar.false_associations \
    --plot-metric followers.follower.after_convergence.range_rms_error_m
