# autotrans-mapper (schema: components/mapper/src/mapper.cpp, MapperParams::schema).
# Depth points fused into an OctoMap with OctoMap's own update; the sensor model and
# clamping below are OctoMap's defaults (those of its graph2tree tool).
# `--set key=value` overrides any key; an unknown key is an error.
resolution: 0.1               # leaf edge, m (the planner's ESDF voxel: config/planner.yaml esdf.resolution)
prob_hit: 0.7                 # occupancy probability of a voxel a point ends in
prob_miss: 0.4                # occupancy probability of a voxel a ray passes through
clamping_min: 0.1192          # a leaf's occupancy probability stays within [clamping_min, clamping_max]
clamping_max: 0.971
occupancy_threshold: 0.5      # a leaf above this probability is occupied
max_range: 8.0                # rays are cut here (and at the cloud's own max_range), m
discretize: false             # true: one ray per endpoint voxel (OctoMap's discretised insertion: faster, not the same map)
rate_hz: 10.0                 # map updates per second on <vehicle>/map
full_period_s: 2.0            # a full map at least this often once increments went out, s
max_incremental_voxels: 1048576  # an update changing more finest voxels goes out as a full map
# The checkpoint (components/mapper/include/autotrans/mapper/checkpoint.hpp): the whole
# tree written to checkpoint_file (a temporary file, flushed, renamed over it) every
# checkpoint_period_s of the clock while frames arrive, and read at start when the file
# exists, so a mapper that died and was started again goes on from its map; a file that
# cannot be read, is truncated, damaged or of another resolution is refused (exit 1,
# the file named). `autotrans mission` sets checkpoint_file to mapper.checkpoint in the
# report folder.
checkpoint_file: ""           # "": no checkpoint
checkpoint_period_s: 1.0      # s; at most this much of the map's history is lost with the process
