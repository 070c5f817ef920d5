<?xml version="1.0"?>
<!-- Static mount of scenario 1: a 0.1 x 0.1 x 0.82 m pole at the world origin; the arm's base_link
     (DH frame 0, rotated 180 deg about z from the REP-103 base frame) sits at z = 0.86 m. -->
<robot name="static_mount">
  <material name="pole_grey"><color rgba="0.45 0.45 0.47 1"/></material>
  <link name="world"/>
  <joint name="pole_fixed_joint" type="fixed">
    <parent link="world"/>
    <child link="pole"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="pole">
    <visual><origin xyz="0 0 0.43" rpy="0 0 0"/><geometry><box size="0.1 0.1 0.82"/></geometry><material name="pole_grey"/></visual>
    <collision><origin xyz="0 0 0.43" rpy="0 0 0"/><geometry><box size="0.1 0.1 0.82"/></geometry></collision>
  </link>
  <joint name="arm_mount_fixed_joint" type="fixed">
    <parent link="pole"/>
    <child link="arm_mount"/>
    <origin xyz="0 0 0.86" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="arm_mount"/>
</robot>
