# Voxels whose state changed since the previous update, as runs over the linear OctoMap key
# index x + 2^16 y + 2^32 z: per run a varint gap, a varint length - 1 and a state byte
# (0 unknown, 1 free, 2 occupied). sequence counts updates from 1.
std_msgs/Header header
float64 resolution
uint32 scans
uint32 sequence
uint32 voxels
uint8[] runs
