# The services as containers on one ground station (host network: DDS discovery as on the host).
# Started by deploy/container/run.sh up (docker-compose against podman's Docker API).
version: "3"
services:
  mapping:
    image: localhost/plan3d:latest
    command: ["serve", "mapping"]
    network_mode: host
    environment: [ "ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-0}" ]
  graph:
    image: localhost/plan3d:latest
    # The site's ROI and flight space (here builtin:house's; mount your own site file for a real site).
    command: ["serve", "graph", "--site", "/opt/plan3d/sites/builtin_house.json"]
    network_mode: host
    environment: [ "ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-0}" ]
  planner:
    image: localhost/plan3d:latest
    command: ["serve", "planner", "--site", "/opt/plan3d/sites/builtin_house.json"]
    network_mode: host
    environment: [ "ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-0}" ]
  scoring:
    image: localhost/plan3d:latest
    command: ["serve", "scoring"]
    network_mode: host
    environment: [ "ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-0}" ]
    deploy: { replicas: 2 }
