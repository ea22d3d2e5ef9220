# KUKA KR 6 R700 sixx: the OPW parameters (m, rad) of Brandstötter, Angerer and Hofbaur's
# ortho-parallel arm with a spherical wrist, as ROS-Industrial's opw_kinematics publishes
# them for this arm (KUKA data sheet: 25 mm shoulder offset, 400 mm base height, 315 mm
# upper arm, 35 mm / 365 mm forearm, 80 mm flange). Zero of the OPW model: arm straight up.
opw_kinematics_geometric_parameters:
  a1: 0.025
  a2: -0.035
  b: 0.000
  c1: 0.400
  c2: 0.315
  c3: 0.365
  c4: 0.080
opw_kinematics_joint_offsets: [0.0, deg(-90.0), 0.0, 0.0, 0.0, 0.0]
opw_kinematics_joint_sign_corrections: [-1, 1, 1, -1, 1, -1]
