# soil_sim's last word (latched): why the run ended, how many messages of
# each recorded topic it published, and the run summary (YAML text).
std_msgs/Header header
int64 step
string status               # "done" or "failed"
string reason               # stop reason ("depth", "floor", "max_time") or the error
int64 cap_force_count
int64 root_state_count
int64 particles_count
int64 contacts_count
int64 diagnostics_count
string summary              # YAML: the batch run's summary.yaml fields
float64 wall_seconds        # wall-clock time of the growth loop [s] (not part of the run's result)
float64 cpu_seconds         # CPU time of soil_sim's thread over the growth loop [s]
float64 graph_seconds       # of wall_seconds, the time spent publishing and waiting for root_growth [s]
