# root_growth -> soil_sim: what the meristem does next (answers the
# RootGrowthRequest of the same step).
std_msgs/Header header
int64 step
float64 growth_rate         # u_g [m/s]
float64[] rest_angle        # rest angle of joint k [rad] (index 0 unused)
float64[] stiffness         # torsional stiffness of joint k [N m/rad] (index 0 unused)
