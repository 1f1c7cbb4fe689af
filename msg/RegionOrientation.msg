# Orientation of the fibres of one region of the grid over the mould.
geometry_msgs/Point min_corner        # m
geometry_msgs/Point max_corner        # m
uint32 fibre_count
float64[9] tensor                     # a_ij = <p_i p_j>, row-major, trace 1 (0 if empty)
float64[3] eigenvalues                # descending
float64[9] eigenvectors               # columns, matching eigenvalues
float64[3] eta                        # orientation numbers <|p.e_i|>
