# Motor commands of the two driven wheels, from motor_driver (sim backend) to the simulator.
# The command is the motor voltage the PI loop asks for (SPEC §1: u1, u2), saturated to the
# motor's supply voltage.
Header header
float64 right   # u1, right wheel motor command [V]
float64 left    # u2, left wheel motor command [V]
