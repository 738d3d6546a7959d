# kind 0: the box min..max; kind 1: the prism of footprint_xy (x0, y0, x1, y1, ...) from z_min to z_max.
uint8 kind
geometry_msgs/Point min
geometry_msgs/Point max
float64[] footprint_xy
float64 z_min
float64 z_max
