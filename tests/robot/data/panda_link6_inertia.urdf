<?xml version="1.0"?>
<!-- A two-joint arm whose link 6 carries the inertia of a published Panda description:
     principal moments (0.00134, 0.00430, 0.00596) kg m^2, and 0.00134 + 0.00430 < 0.00596
     (the triangle inequality of a rigid body fails). Given here about axes turned 30 deg
     about z, so the loader has to find the principal moments itself. -->
<robot name="panda_like">
  <link name="panda_link0"/>
  <link name="panda_link5">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.06 0 0"/>
      <mass value="1.67"/>
      <inertia ixx="0.00208" ixy="-0.0012817176" ixz="0" iyy="0.00356" iyz="0" izz="0.00596"/>
    </inertial>
  </link>
  <link name="panda_link8"/>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link0"/><child link="panda_link5"/>
    <origin xyz="0 0 0.333"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="2.6" effort="12"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-0.01" upper="3.7" velocity="2.6" effort="12"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link6"/><child link="panda_link8"/>
    <origin xyz="0.088 0 0"/>
  </joint>
</robot>
