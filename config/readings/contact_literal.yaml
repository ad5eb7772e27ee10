# §2.3.2: "We approximate each robot segment as a set of points spaced
# dx_segment = 0.001 m apart ... the normal force centered at the point is approximated
# as F_N = (k_wall · d_N + c_wall · v_N) · dx_segment"; Table 3: "dx_segment  Point
# resolution for collision dynamics (m)  0.01".
# Reading: the points 1 mm apart as the text says, each with the factor 0.01 m of
# Table 3 (SPEC ties the factor to the spacing: a force per unit length). The walls are
# then 10x stiffer per unit length of outline.
contact:
  dx_segment: 0.001
  force_factor: 0.01
