# The contact network at one step (N per unit thickness): particle pairs (and
# pairs within the cohesive reach), particle-wall contacts and the root's
# contacts, one entry per contact. The force on body i is
#   (normal_force + damping_force + cohesive_force) n + tangential_force t,
# n = (normal_x, normal_y) from j towards i, t = (-n_y, n_x); j feels the opposite.
# A bag recorded before kind and the parts were added has pairs only, and
# normal_force / tangential_force as below (readers: missing kind = PAIR).
std_msgs/Header header
int64 step
uint8 PAIR = 0              # i, j particles, i < j
uint8 WALL = 1              # i particle, j wall (0 floor, 1 left, 2 right)
uint8 ROOT = 2              # i particle, j root body (0 seed ... last = meristem)
uint8 ROOT_WALL = 3         # i root body (an end cap), j wall
uint8 ROOT_SELF = 4         # i, j non-adjacent root bodies
bool exact                  # true: the parts of this step's force pass; false: read off
                            # the state (no dashpots, tangential = spring -K_t*delta_t)
int32[] i
int32[] j
uint8[] kind
float64[] normal_force      # elastic K_n*overlap [N], > 0 compressive
float64[] tangential_force  # [N] (spring and dashpot, Coulomb-capped)
float64[] damping_force     # normal dashpot [N]
float64[] cohesive_force    # adhesion [N], <= 0
bool[] sliding              # at the Coulomb limit (exact passes only)
float64[] point_x           # contact point, midway in the overlap [m]
float64[] point_y
float64[] normal_x          # unit normal, from j towards i
float64[] normal_y
float64[] branch_ax         # branch line [m]: a on i's side (a centre, an end cap's
float64[] branch_ay         # centre, a closest point of a root axis), b on j's (a
float64[] branch_bx         # centre, a foot on the wall, the closest point of the
float64[] branch_by         # root's axis)
