<?xml version="1.0"?>
<!-- hostile: a floating joint on the chain -->
<!--
  ABB IRB140, serial chain base_link -> link_1 ... link_6 -> tool0 (flange).

  Kinematics: from the public parameters (the ROS-Industrial description of the IRB140,
  see docs/robots.md#robots-irb140). Joint origins are given in the parent link frame, at
  q = 0 every link frame is parallel to base_link; the arm then stands with the upper arm
  vertical and the forearm horizontal along +x. tool0 = link_6 rotated +90 deg about y,
  so tool0's z axis (the tool approach direction) is link_6's x axis.
  Position limits and maximum speeds are the IRB140 data-sheet values (the IRB140T is
  faster on axes 1-2: 250 deg/s); all in SI (rad, rad/s).
  Against the standard DH table of docs/robots.md, (theta, d, a, alpha) = (q1, 0.352, 0.070, -pi/2),
  (q2, 0, 0.360, 0), (q3, 0, 0, pi/2), (q4, 0.380, 0, -pi/2), (q5, 0, 0, pi/2), (q6, 0.065, 0,
  pi/2): theta = q + (0, -pi/2, pi, 0, 0, 0), same joint directions, and tool0 = DH frame 6
  rotated -pi/2 about its x (checked in tests/robot/kinematics_test.cpp).

  ESTIMATES (not published by ABB, chosen for this project):
  * Masses: total 98 kg (the data-sheet figure) split as base 27, link_1 28, link_2 12,
    link_3 18, link_4 9, link_5 3.5, link_6 0.5 kg, by the visible size of each casting
    and the motors it carries (link_1 carries the axis-2 motor, link_3 the wrist motors).
  * Inertias: each link a uniform solid of the stated size about its own centre of mass:
      base_link  cylinder r 0.15 h 0.104 (axis z)     com (0, 0, 0.052)
      link_1     cylinder r 0.12 h 0.248 (axis z)     com (0.02, 0, 0.12)
      link_2     box 0.10 x 0.12 x 0.36               com (0, 0, 0.18)
      link_3     box 0.20 x 0.15 x 0.15               com (0.05, 0, 0)
      link_4     cylinder r 0.05 h 0.30 (axis x)      com (-0.15, 0, 0) (forearm tube,
                                                      link_4's frame is at the wrist centre)
      link_5     cylinder r 0.045 h 0.09 (axis x)     com (0.02, 0, 0)
      link_6     disc r 0.032 h 0.01 (axis x)         com (-0.005, 0, 0)
  * Effort limits: about twice the static gravity torque with the 6 kg payload 0.05 m in
    front of the flange, arm stretched horizontally (axis 2: 226 N m, axis 3: 74 N m,
    axis 5: 7.8 N m static); axis 1 as axis 2, axis 4 as axis 5, axis 6 half of axis 5.
    Only for plausibility checks; the controller of this project does not use torques.
-->
<robot name="abb_irb140">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.052" rpy="0 0 0"/>
      <mass value="27.0"/>
      <inertia ixx="0.1762" ixy="0" ixz="0" iyy="0.1762" iyz="0" izz="0.3037"/>
    </inertial>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0.02 0 0.12" rpy="0 0 0"/>
      <mass value="28.0"/>
      <inertia ixx="0.2443" ixy="0" ixz="0" iyy="0.2443" iyz="0" izz="0.2016"/>
    </inertial>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.1440" ixy="0" ixz="0" iyy="0.1396" iyz="0" izz="0.0244"/>
    </inertial>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="18.0"/>
      <inertia ixx="0.0675" ixy="0" ixz="0" iyy="0.09375" iyz="0" izz="0.09375"/>
    </inertial>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="-0.15 0 0" rpy="0 0 0"/>
      <mass value="9.0"/>
      <inertia ixx="0.01125" ixy="0" ixz="0" iyy="0.07313" iyz="0" izz="0.07313"/>
    </inertial>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.003544" ixy="0" ixz="0" iyy="0.004134" iyz="0" izz="0.004134"/>
    </inertial>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="-0.005 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000256" ixy="0" ixz="0" iyy="0.0001322" iyz="0" izz="0.0001322"/>
    </inertial>
  </link>
  <link name="tool0"/>

  <!-- limits: lower/upper [rad], velocity [rad/s], effort [N m] -->
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.104" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -180 .. 180 deg, 200 deg/s -->
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.490658503988659" effort="450"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.070 0 0.248" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -90 .. 110 deg, 200 deg/s -->
    <limit lower="-1.5707963267948966" upper="1.9198621771937625" velocity="3.490658503988659" effort="450"/>
  </joint>
  <joint name="joint_3" type="floating">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.360" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -230 .. 50 deg, 260 deg/s -->
    <limit lower="-4.014257279586958" upper="0.8726646259971648" velocity="4.537856055185257" effort="150"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.380 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <!-- -200 .. 200 deg, 360 deg/s -->
    <limit lower="-3.490658503988659" upper="3.490658503988659" velocity="6.283185307179586" effort="16"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -115 .. 115 deg, 360 deg/s -->
    <limit lower="-2.007128639793479" upper="2.007128639793479" velocity="6.283185307179586" effort="16"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.065 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <!-- -400 .. 400 deg, 450 deg/s -->
    <limit lower="-6.981317007977318" upper="6.981317007977318" velocity="7.853981633974483" effort="8"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
