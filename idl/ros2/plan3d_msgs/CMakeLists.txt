# A ROS 2 package (colcon build) for ROS 2 nodes that talk to plan3d's services: its generated
# types have the same DDS names and byte layout as plan3d's own IDL. Not part of plan3d's build.
cmake_minimum_required(VERSION 3.16)
project(plan3d_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(octomap_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/ViewPose.msg msg/Region.msg msg/CandidateGraph.msg msg/PlanViewpoint.msg msg/Segment.msg msg/Plan.msg
  msg/Progress.msg msg/Cancel.msg msg/ServiceStatus.msg msg/OccupancyUpdate.msg msg/ScoringJob.msg
  msg/ScoringTask.msg msg/ScoredView.msg msg/ScoringResult.msg srv/Plan.srv srv/Graph.srv
  DEPENDENCIES std_msgs geometry_msgs octomap_msgs)
ament_package()
