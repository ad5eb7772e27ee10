# shcsnake — quick (CI) scale: only the keys that differ from config/config.yaml, which
# Snakemake (and the shcsnake commands' --config) merge this file over. 6 uneven
# channels in 2 shards, 10 s open-water and straight runs (20 s uneven), widths every
# 0.05 m, 5 learning iterations, 1,000 bootstrap resamples, 2 channel draws, a 2-trajectory
# screening of 2 channels a point; everything else is the
# paper's. Drives CI and the committed reference under reports/reference/:
#   snakemake --cores 2 --configfile config/quick.yaml

replicates: 2

open_water:
  duration: 10.0

straight:
  duration: 10.0
  width_step: 0.05

uneven:
  duration: 20.0
  n_channels: 6
  shards: 2

bends:
  duration: 30.0
  n_s: 3
  n_t: 3
  shards: 2

learning:
  max_iterations: 5

stats:
  n_resamples: 1000

screening:                  # a tiny design: 2 Morris trajectories, 2 channels a point
  trajectories: 2
  n_channels: 2
  n_resamples: 100
