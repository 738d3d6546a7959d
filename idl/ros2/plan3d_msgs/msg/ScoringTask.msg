uint64 job
uint32 task
string worker
uint32 first
ViewPose[] views
