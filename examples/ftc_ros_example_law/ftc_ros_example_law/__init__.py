"""An example ftc_ros control law packaged as a plugin: computed-torque PD control."""
