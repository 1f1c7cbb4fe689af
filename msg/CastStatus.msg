# Progress of a running cast (published on ~status).
std_msgs/Header header
float64 sim_time_s            # simulated time since the start of the cast
int64 step                    # time steps taken
string phase                  # filling | flowing | settled | done
float64 poured_fraction       # poured concrete mass / scheduled mass, 0..1
float64 kinetic_energy_J
float64 max_speed_m_per_s
uint32 contact_count          # active contacts in the last step
float64 real_time_factor      # simulated seconds per wall-clock second
float64 eta_s                 # estimated wall-clock seconds to the end (-1 unknown)
uint32 element_count
uint32 fibre_count
