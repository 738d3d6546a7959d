# A camera pose: position (m, world frame), yaw about z (deg, 0 = +x), pitch (deg, within [-90, 0]).
geometry_msgs/Point position
float64 yaw_deg
float64 pitch_deg
