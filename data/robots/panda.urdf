<?xml version="1.0"?>
<!--
  Franka Emika Panda, serial chain panda_link0 -> panda_link1 ... panda_link7 -> tool0 (flange).

  Kinematics: from Franka's public modified (Craig) DH table (docs/robots.md#robots-panda):
  row i is T_(i-1),i = Rx(alpha) Tx(a) Rz(q_i) Tz(d), so joint i's origin in its parent link is
  xyz = (a, -d sin(alpha), d cos(alpha)), rpy = (alpha, 0, 0), axis z; the flange row is
  Tz(0.107). Every link frame is the DH frame of its joint (checked against the DH chain in
  tests/robot/panda_kinematics_test.cpp). At q = 0 the arm stands upright and the flange is at
  (0.088, 0, 0.926) m with its z axis pointing down.
  tool0 is the flange (Franka's panda_link8) with its orientation: z out of the flange face,
  the tool approach direction, as tool0 of the IRB140. Franka's hand, mounted at -45 deg about
  z, is not part of this description: the project's gripper is in the scene file.

  Limits: position and velocity from the same table (rad, rad/s). Effort: 87 N m on joints 1-4
  and 12 N m on joints 5-7, Franka's published torque limits (docs/robots.md#robots-panda); only for
  plausibility checks, the controller of this project does not use torques.

  ESTIMATES (published Panda inertias disagree between sources and several break the
  triangle inequality, e.g. link 6; none of them is used here):
  * Masses: 18.5 kg in all, split as link0 2.5, link1 3.0, link2 3.0, link3 2.5, link4 2.5,
    link5 3.0, link6 1.5, link7 0.5 kg by the visible size of each housing.
  * Inertias: each link a uniform solid about its own centre of mass, so the principal
    moments are positive and satisfy the triangle inequality:
      panda_link0  cylinder r 0.09  h 0.14 (axis z)   com (0, 0, 0.07)       the base
      panda_link1  cylinder r 0.06  h 0.20 (axis z)   com (0, 0, -0.10)      below joint 2
      panda_link2  cylinder r 0.06  h 0.20 (axis y)   com (0, -0.10, 0)      towards joint 3
      panda_link3  cylinder r 0.06  h 0.20 (axis z)   com (0.04, 0, -0.08)   towards joint 4
      panda_link4  cylinder r 0.06  h 0.20 (axis y)   com (-0.04, 0.08, 0)   the forearm's start
      panda_link5  cylinder r 0.055 h 0.30 (axis z)   com (0, 0.03, -0.12)   the forearm
      panda_link6  box 0.12 x 0.08 x 0.08             com (0.05, 0, 0)       towards joint 7
      panda_link7  cylinder r 0.045 h 0.05 (axis z)   com (0, 0, 0.08)       the flange
-->
<robot name="franka_panda">
  <link name="panda_link0">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.009146" ixy="0" ixz="0" iyy="0.009146" iyz="0" izz="0.010125"/>
    </inertial>
  </link>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0 0 -0.10" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0127" ixy="0" ixz="0" iyy="0.0127" iyz="0" izz="0.0054"/>
    </inertial>
  </link>
  <link name="panda_link2">
    <inertial>
      <origin xyz="0 -0.10 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0127" ixy="0" ixz="0" iyy="0.0054" iyz="0" izz="0.0127"/>
    </inertial>
  </link>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.04 0 -0.08" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.010583" ixy="0" ixz="0" iyy="0.010583" iyz="0" izz="0.0045"/>
    </inertial>
  </link>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.04 0.08 0" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.010583" ixy="0" ixz="0" iyy="0.0045" iyz="0" izz="0.010583"/>
    </inertial>
  </link>
  <link name="panda_link5">
    <inertial>
      <origin xyz="0 0.03 -0.12" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.024769" ixy="0" ixz="0" iyy="0.024769" iyz="0" izz="0.0045375"/>
    </inertial>
  </link>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.0026" iyz="0" izz="0.0026"/>
    </inertial>
  </link>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0003573" ixy="0" ixz="0" iyy="0.0003573" iyz="0" izz="0.00050625"/>
    </inertial>
  </link>
  <link name="tool0"/>

  <!-- limits: lower/upper [rad], velocity [rad/s], effort [N m] -->
  <joint name="panda_joint1" type="revolute">
    <!-- DH a 0, d 0.333, alpha 0 -->
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <!-- DH a 0, d 0, alpha -pi/2 -->
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.1750" effort="87"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <!-- DH a 0, d 0.316, alpha pi/2 -->
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <!-- DH a 0.0825, d 0, alpha pi/2 -->
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.1750" effort="87"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <!-- DH a -0.0825, d 0.384, alpha -pi/2 -->
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <!-- DH a 0, d 0, alpha pi/2 -->
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.6100" effort="12"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <!-- DH a 0.088, d 0, alpha pi/2 -->
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>
  <joint name="panda_joint7-tool0" type="fixed">
    <!-- the flange: d 0.107 along joint 7's axis -->
    <parent link="panda_link7"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
