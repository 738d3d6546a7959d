ViewPose pose
uint8 type        # 0 capture, 1 matching, 2 home
float64 information
uint32 node
