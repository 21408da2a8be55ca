# Soil particle states at one step (SI units, REP 103), stamped with sim time.
std_msgs/Header header
int64 step          # integer step counter (the clock)
float64[] x         # centre [m]
float64[] y
float64[] theta     # rotation [rad]
float64[] vx        # velocity [m/s]
float64[] vy
float64[] omega     # spin [rad/s]
float64[] radius    # [m]
