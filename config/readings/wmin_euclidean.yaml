# §2.3.3: "If the distance between y_upper,i or y_lower,i and any point on the opposite
# boundary is less than the minimum channel width W_min = 0.30 m ..., the i-th upper
# and lower points are replaced. Similarly, the i-th points are regenerated if the
# distance between y_upper,i and y_lower,i exceeds W_max = 0.5 m".
# Reading: W_min as the Euclidean distance from each new point to the opposite polyline
# ("any point on the opposite boundary"), SPEC's first choice. The default checks W_min
# the same way as the next sentence checks W_max, vertically between y_upper,i and
# y_lower,i (uneven.width_min_rule: vertical), which the sensitivity study supports
# (docs/fidelity.md §6).
uneven:
  width_min_rule: euclidean
