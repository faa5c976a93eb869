# One device of the daemon as its driver reports it.
uint8 ROLE_GLOVE=1
uint8 ROLE_TRACKER=2
uint8 STATE_CONNECTING=1
uint8 STATE_STREAMING=2
uint8 STATE_LOST=3

uint8 role
string spec
uint32 hand
bool connected
uint8 state
float64 sample_rate_hz
int64 last_sample_age_ns
uint64 samples
uint64 errors
uint64 resyncs
uint64 reconnects
string last_error
