geometry_msgs/Point[] points
