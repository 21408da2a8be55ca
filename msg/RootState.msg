# The root's shape at one step: joint points A1 (the seed) ... tip.
std_msgs/Header header
int64 step
int32 elements      # spheroline elements, the meristem included
float64 radius      # R_r [m]
float64[] joint_x   # [m], elements + 1 points
float64[] joint_y
float64[] angle     # axis angle of each element [rad]
