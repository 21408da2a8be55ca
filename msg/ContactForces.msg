# The particle contact network at one step: elastic normal force K_n*overlap
# and tangential spring force -K_t*delta_t per touching pair (N per unit
# thickness), and the contact point.
std_msgs/Header header
int64 step
int32[] i                   # particle indices, i < j
int32[] j
float64[] normal_force      # [N], > 0 compressive
float64[] tangential_force  # [N]
float64[] point_x           # [m]
float64[] point_y
