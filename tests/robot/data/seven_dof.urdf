<?xml version="1.0"?>
<!--
  A 7-joint test robot (not a real machine): mixed joint axes (also oblique and not
  normalised), one prismatic and one continuous joint, fixed joints between moving ones,
  origins with non-zero rpy, inertials with rotated frames and products of inertia, a
  massive link hanging off the chain by a fixed joint (sensor) and a moving branch off
  the chain (finger) that the model freezes at zero. Chain: world -> tip.
-->
<robot name="seven_dof">
  <link name="world"/>
  <link name="pedestal">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <link name="l1">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0.1 0.2 0.3"/>
      <mass value="4"/>
      <inertia ixx="0.04" ixy="0.001" ixz="-0.002" iyy="0.05" iyz="0.003" izz="0.02"/>
    </inertial>
  </link>
  <link name="l2">
    <inertial>
      <origin xyz="0.15 -0.01 0.02" rpy="-0.3 0.1 0.5"/>
      <mass value="3"/>
      <inertia ixx="0.01" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <link name="l2_bracket">
    <inertial>
      <origin xyz="0.02 0 0.01" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="l3">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0.4 0"/>
      <mass value="2"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="0" iyy="0.012" iyz="0.0002" izz="0.011"/>
    </inertial>
  </link>
  <link name="l4">
    <inertial>
      <origin xyz="0 0.03 0.05" rpy="0.2 -0.1 0.7"/>
      <mass value="1.5"/>
      <inertia ixx="0.006" ixy="0" ixz="0" iyy="0.005" iyz="0.0004" izz="0.003"/>
    </inertial>
  </link>
  <link name="l5">
    <inertial>
      <origin xyz="0.04 0.01 -0.02" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0.0001" iyy="0.002" iyz="0" izz="0.0015"/>
    </inertial>
  </link>
  <link name="l5_offset"/>
  <link name="l6">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0.3 0.3 0.3"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <link name="l7">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <link name="sensor">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="finger">
    <inertial>
      <origin xyz="0 0.01 0.02" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00001"/>
    </inertial>
  </link>
  <link name="tip"/>

  <joint name="world_pedestal" type="fixed">
    <parent link="world"/>
    <child link="pedestal"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0.05 -0.1 0.8"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/>
    <child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="2.0" effort="100"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.05 0.02 0.15" rpy="0.4 -0.2 0.1"/>
    <axis xyz="0 2 2"/>
    <limit lower="-1.5" upper="2.0" velocity="1.5" effort="80"/>
  </joint>
  <joint name="l2_bracket_joint" type="fixed">
    <parent link="l2"/>
    <child link="l2_bracket"/>
    <origin xyz="0.3 0 0.02" rpy="0 0.5 0"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="l2_bracket"/>
    <child link="l3"/>
    <origin xyz="0.02 0.01 0" rpy="-0.2 0 0.6"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.25" velocity="0.5" effort="200"/>
  </joint>
  <joint name="j4" type="continuous">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.2 0 0.03" rpy="0.7 0.1 -0.3"/>
    <axis xyz="1 1 0"/>
    <limit velocity="3.0" effort="30"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0 0.05 0.12" rpy="0 -0.6 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="3.5" effort="20"/>
  </joint>
  <joint name="l5_offset_joint" type="fixed">
    <parent link="l5"/>
    <child link="l5_offset"/>
    <origin xyz="0.08 0 -0.01" rpy="0.2 0.3 -0.4"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5_offset"/>
    <child link="l6"/>
    <origin xyz="0.01 0 0.02" rpy="0 0 0.9"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.0" upper="3.0" velocity="4.0" effort="10"/>
  </joint>
  <joint name="j7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="0 0.02 0.07" rpy="-0.5 0.2 0.1"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-4.0" upper="4.0" velocity="5.0" effort="5"/>
  </joint>
  <joint name="l7_sensor" type="fixed">
    <parent link="l7"/>
    <child link="sensor"/>
    <origin xyz="0.04 0 0" rpy="0 1.2 0"/>
  </joint>
  <joint name="l7_finger" type="prismatic">
    <parent link="l7"/>
    <child link="finger"/>
    <origin xyz="0.05 0.02 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="20"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="sensor"/>
    <child link="tip"/>
    <origin xyz="0 0.01 0.03" rpy="0.1 -0.2 0.3"/>
  </joint>
</robot>
