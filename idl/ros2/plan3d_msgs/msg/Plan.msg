std_msgs/Header header
string method
string status
string budget_kind
float64 budget
float64 length_m
float64 flight_time_s
float64 total_time_s
float64 objective
uint32 surface_voxels
uint32 observed_voxels
PlanViewpoint[] viewpoints
Segment[] segments
bool check_ok
string[] check_errors
float64 planning_s
string objective_model   # best-views | paper | uncertainty
uint32 roi_voxels        # non-free ROI voxels (occupied or unknown)
uint64 evaluations       # gain evaluations
string seed              # the path the method kept (portfolio: recursive | cost-benefit | greedy-tour | greedy)
string options           # the settings it was planned with (JSON, as plan.json's "options")
bool has_origin                 # the site's WGS84 origin of the East-North-Up frame positions are in
float64 origin_latitude_deg
float64 origin_longitude_deg
float64 origin_height_m         # above the WGS84 ellipsoid
