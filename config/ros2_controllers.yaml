# ros2_control controllers for an arm driven by ftc_ros's controller_node (docs/real-robot.md).
# The controller manager runs the hardware at 1 kHz (the paper's Ts = 1 ms); joint_state_broadcaster
# publishes /joint_states (every joint with state interfaces, in the hardware's order: controller_node
# takes them by name); the effort controller takes std_msgs/Float64MultiArray on
# /effort_controller/commands in the order of its `joints`, which controller_node's parameter `joints`
# must equal:
#   controller_node --ros-args -p command_interface:=ros2_control -p "joints:=[joint1, joint2, joint3]"
controller_manager:
  ros__parameters:
    update_rate: 1000   # Hz

    joint_state_broadcaster:
      type: joint_state_broadcaster/JointStateBroadcaster

    effort_controller:
      type: effort_controllers/JointGroupEffortController

effort_controller:
  ros__parameters:
    joints:             # the URDF's joints (urdf/tx60l_3dof.urdf); for another arm, its own
      - joint1
      - joint2
      - joint3
    # forward_command_controller drops a command whose length differs from `joints` and holds the last
    # one it took; controller_node never sends a non-finite value (max_effort guard).
