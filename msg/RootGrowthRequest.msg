# soil_sim -> root_growth: the meristem needs the growth rules' answer before
# soil_sim takes another step (kind START when the root is planted, MATURE
# when the meristem has reached l_g). soil_sim waits for the GrowthCommand
# with the same step, so the run does not depend on scheduling.
std_msgs/Header header
uint8 START = 0
uint8 MATURE = 1
uint8 kind
int64 step
float64[] angle             # axis angle of root bodies 0 (seed) .. n (meristem) [rad]
float64 mean_diameter       # soil <d> [m]
float64 relaxation_time     # t_g = sqrt(<d>/g) [s]
