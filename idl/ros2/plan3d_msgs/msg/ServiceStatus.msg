std_msgs/Header header
string service
string instance
string version
bool alive
float64 load
uint64 handled
string last_error
