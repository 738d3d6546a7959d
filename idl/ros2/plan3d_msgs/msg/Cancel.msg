# Cancels request client/seq (seq < 0: every request of that client).
uint64 client
int64 seq
