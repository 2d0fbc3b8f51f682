"""The arm and its world: the Pinocchio model, the RK4 plant (Eq. 3), actuator faults (Eq. 2, 55), the
uncertainty Xi (Eq. 46), encoders, the reference of Eq. 45, forward kinematics and the packaged
data.
"""
