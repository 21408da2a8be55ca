# Health of the DEM run, published every diagnostics interval (SI units).
std_msgs/Header header
int64 step                  # integer step counter (the clock)
float64 kinetic_energy      # J per unit thickness
float64 mean_speed_ratio    # <|v|> / sqrt(g <d>)
float64 max_overlap_ratio   # largest overlap / R_min
int64 contacts              # touching particle pairs
float64 coordination        # (2 pair + wall contacts) / N
float64 packing_fraction    # phi in the window away from walls and surface
