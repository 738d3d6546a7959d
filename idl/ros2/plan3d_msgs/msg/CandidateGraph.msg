std_msgs/Header header
ViewPose[] views
float32[] information
uint32[] edge_a
uint32[] edge_b
float32[] edge_length_m
uint32 rrt_edges
uint32 components
uint32 largest_component
float64 voxel_size_m
uint32 surface_voxels
uint32 roi_nonfree_voxels
float64 scoring_s
float64 motions_s
uint32 map_sequence     # built from the mapping service's map after this update
uint32 map_scans        # which had integrated this many scans
string params           # the settings it was built with (JSON: site, graph, camera, seeds)
string file             # its graph file in the graph service's graph folder ("" if not saved)
