# cmd_mux: teleop/cmd_vel has priority over controller/cmd_vel; the winner goes to cmd_vel.
# ~active_source (latched std_msgs/String) says who drives: teleop, autonomy or none.
teleop_timeout: 1.0     # teleop silence after which the autonomy drives again [s]
autonomy_timeout: 0.5   # autonomy silence after which nobody drives (one zero is sent) [s]
rate: 20.0              # how often the source in charge is re-checked [Hz]
