# §2.3.3: "If the distance between y_upper,i or y_lower,i and any point on the opposite
# boundary is less than the minimum channel width W_min = 0.30 m ..., the i-th upper
# and lower points are replaced. Similarly, the i-th points are regenerated if the
# distance between y_upper,i and y_lower,i exceeds W_max = 0.5 m".
# Reading: W_min checked the same way as the next sentence checks W_max, vertically
# between y_upper,i and y_lower,i at the same x (SPEC: Euclidean distance to the
# opposite polyline). Bends can then be narrower than W_min across the channel.
uneven:
  width_min_rule: vertical
