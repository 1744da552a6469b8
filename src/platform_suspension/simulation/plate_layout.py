"""How the plate's arrays are packed: the design row, the stored history, the returned sums."""

# Design row of one candidate: the 1-DOF unit's spring stiffness k (one of four) and damping
# level (c, c_sky or command) per direction.
D_K, D_LEVEL = 0, 1  # + 2 * axis
D_SIZE = 4

# Rows of the stored history (then P_ROWS rows per damper from OUT_FIXED on).
OUT_SEAT_X, OUT_SEAT_Y, OUT_SEAT_ACC_X, OUT_SEAT_ACC_Y = 0, 1, 2, 3
OUT_THETA, OUT_OMEGA, OUT_ALPHA, OUT_COM_X, OUT_COM_Y = 4, 5, 6, 7, 8
OUT_FIXED = 9
P_FORCE, P_DEFLECTION, P_RELATIVE_VELOCITY, P_ABSOLUTE_VELOCITY, P_COMMAND = 0, 1, 2, 3, 4
P_ROWS = 5

# Sums returned per run: squared seat relative displacement in x and y, squared rotation.
S_X, S_Y, S_THETA = 0, 1, 2
S_SIZE = 3
