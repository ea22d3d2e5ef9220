# ABB IRB 2400/10: the OPW parameters (m, rad) of Brandstötter, Angerer and Hofbaur's
# ortho-parallel arm with a spherical wrist, as ROS-Industrial's opw_kinematics publishes
# them for this arm (ABB data sheet: 100 mm shoulder offset, 615 mm base height, 705 mm
# upper arm, 135 mm / 755 mm forearm, 85 mm flange). Zero of the OPW model: arm straight up.
opw_kinematics_geometric_parameters:
  a1: 0.100
  a2: -0.135
  b: 0.000
  c1: 0.615
  c2: 0.705
  c3: 0.755
  c4: 0.085
opw_kinematics_joint_offsets: [0.0, 0.0, deg(-90.0), 0.0, 0.0, 0.0]
opw_kinematics_joint_sign_corrections: [1, 1, 1, 1, 1, 1]
