uint64 job
octomap_msgs/Octomap map
Region roi
geometry_msgs/Point bounds_min
geometry_msgs/Point bounds_max
float32[] mesh_vertices
uint32[] mesh_triangles
uint32 width
uint32 height
float64 focal_px
string params           # InfoParams as JSON (docs/FORMATS.md)
bool use_mesh
