# Fibre orientation of the whole cast and per region (published on ~orientation).
std_msgs/Header header
uint32 fibre_count
float64[9] tensor                     # global a_ij, row-major, trace 1
float64[3] eta_direct                 # <|p.e_i|>, i = x, y, z
float64[3] alpha_inductive            # virtual inductive test: dL_i / sum dL, sums to 1
float64[3] eta_inductive              # 0.895 alpha_i^0.542 (the paper's conversion)
uint32[3] grid                        # regions along x, y, z
sfrscc_dem/RegionOrientation[] regions  # x fastest, then y, then z
