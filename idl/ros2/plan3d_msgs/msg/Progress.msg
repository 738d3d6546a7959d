# Progress of a plan request: client and seq as in the request header (rmw_cyclonedds' guid/seq).
std_msgs/Header header
uint64 client
int64 seq
string stage
float64 fraction
uint32 views
float64 objective
