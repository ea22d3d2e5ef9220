<?xml version="1.0"?>
<!-- Epson LS6-B602S SCARA written from Epson's specification sheet: arm 1 325 mm,
     arm 2 275 mm (reach 600 mm), J3 stroke 200 mm (the quill moves down), J1 +-132 deg,
     J2 +-150 deg, J4 +-360 deg. The mounting height of J1 (0.184 m) and of the quill end
     above the base are illustrative. An RRTR SCARA: solver 19. -->
<robot name="epson_ls6_b602s">
  <link name="base_link"/>
  <link name="arm_1"/>
  <link name="arm_2"/>
  <link name="quill"/>
  <link name="flange"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="arm_1"/>
    <origin xyz="0 0 0.184" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.3038" upper="2.3038" effort="0" velocity="7.33"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="arm_1"/>
    <child link="arm_2"/>
    <origin xyz="0.325 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="0" velocity="7.33"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="arm_2"/>
    <child link="quill"/>
    <origin xyz="0.275 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.2" effort="0" velocity="1.1"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="quill"/>
    <child link="flange"/>
    <origin xyz="0 0 -0.05" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-6.2832" upper="6.2832" effort="0" velocity="45.7"/>
  </joint>
</robot>
