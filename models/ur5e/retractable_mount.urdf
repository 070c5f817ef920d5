<?xml version="1.0"?>
<!-- Retractable ceiling gantry of scenarios 2 and 3: gantry frame at z = 2.9 m, a carriage beam
     0.6 m below it moving along world x in [-1, 1] m, a trolley along world y in [-1, 1] m, and a
     downward extension in [0, 0.5] m; the arm hangs upside down with its base at
     (x, y, 1.69 - z_ext). Prismatic joints move along world axes so joint values are world
     coordinates. Velocity 3.15 m/s as in the baseline. -->
<robot name="retractable_mount">
  <material name="gantry_grey"><color rgba="0.55 0.56 0.58 1"/></material>
  <link name="world"/>
  <joint name="gantry_fixed_joint" type="fixed">
    <parent link="world"/>
    <child link="gantry_frame"/>
    <origin xyz="0 0 2.9" rpy="0 0 0"/>
  </joint>
  <link name="gantry_frame">
    <visual><origin xyz="0 1.35 0.04" rpy="0 0 0"/><geometry><box size="2.6 0.08 0.08"/></geometry><material name="gantry_grey"/></visual>
    <collision><origin xyz="0 1.35 0.04" rpy="0 0 0"/><geometry><box size="2.6 0.08 0.08"/></geometry></collision>
    <visual><origin xyz="0 -1.35 0.04" rpy="0 0 0"/><geometry><box size="2.6 0.08 0.08"/></geometry><material name="gantry_grey"/></visual>
    <collision><origin xyz="0 -1.35 0.04" rpy="0 0 0"/><geometry><box size="2.6 0.08 0.08"/></geometry></collision>
  </link>
  <joint name="x_move_joint" type="prismatic">
    <parent link="gantry_frame"/>
    <child link="x_carriage"/>
    <origin xyz="0 0 -0.6" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="3.15" effort="1000"/>
  </joint>
  <link name="x_carriage">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.1 2.78 0.06"/></geometry><material name="gantry_grey"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.1 2.78 0.06"/></geometry></collision>
    <visual><origin xyz="0 1.35 0.32" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.58"/></geometry><material name="gantry_grey"/></visual>
    <collision><origin xyz="0 1.35 0.32" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.58"/></geometry></collision>
    <visual><origin xyz="0 -1.35 0.32" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.58"/></geometry><material name="gantry_grey"/></visual>
    <collision><origin xyz="0 -1.35 0.32" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.58"/></geometry></collision>
  </link>
  <joint name="y_move_joint" type="prismatic">
    <parent link="x_carriage"/>
    <child link="y_trolley"/>
    <origin xyz="0 0 -0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="3.15" effort="1000"/>
  </joint>
  <link name="y_trolley">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.2 0.2 0.06"/></geometry><material name="gantry_grey"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.2 0.2 0.06"/></geometry></collision>
  </link>
  <joint name="z_move_joint" type="prismatic">
    <parent link="y_trolley"/>
    <child link="z_extension"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.5" velocity="3.15" effort="1000"/>
  </joint>
  <link name="z_extension">
    <visual><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="1.2"/></geometry><material name="gantry_grey"/></visual>
    <collision><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="1.2"/></geometry></collision>
  </link>
  <joint name="arm_mount_fixed_joint" type="fixed">
    <parent link="z_extension"/>
    <child link="arm_mount"/>
    <origin xyz="0 0 -0.61" rpy="3.141592653589793 0 3.141592653589793"/>
  </joint>
  <link name="arm_mount"/>
</robot>
