# The soil's force on the root cap (the meristem) at one step.
std_msgs/Header header
int64 step
float64 axial       # along -axis [N per unit thickness], > 0 resists growth
float64 force_x     # total soil force on the meristem [N]
float64 force_y
int32 contacts      # particles touching the meristem
float64 tip_x       # free end of the meristem [m]
float64 tip_y
float64 depth       # below the surface (bottom of the seed) [m]
int32 elements
