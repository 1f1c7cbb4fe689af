# Every fibre of the cast (published on ~fibres/states), frame "formwork".
std_msgs/Header header
uint32[] id
geometry_msgs/Point[] centroid        # m
geometry_msgs/Vector3[] direction     # unit shaft direction p (tip to tip)
int32[] region                        # index of the orientation region (x fastest), -1 outside
