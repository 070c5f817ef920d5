<?xml version="1.0"?>
<!-- UR5e with its wrist RGB-D camera: the single robot description of nbvsc.
     Joint origins are the published standard DH parameters (d1 0.1625, a2 -0.425, a3 -0.3922,
     d4 0.1333, d5 0.0997, d6 0.0996; alpha pi/2, 0, 0, pi/2, -pi/2, 0) written as
     origin_i = Tx(a_(i-1)) Rx(alpha_(i-1)) Tz(d_i), every joint about its local z, so that each link
     frame is the DH frame and base_link -> tool0 is exactly the DH forward kinematics T06.
     base_link is DH frame 0 (UR's controller "base" frame); a mount attaches it at its "arm_mount".
     Collision primitives follow the measured link radii (0.06 shoulder/upper arm/elbow, 0.04-0.045
     forearm/wrists); visuals are the same primitives, coloured.
     camera_optical: 2 cm off tool0 along tool z, optical convention (z forward, x right, y down),
     rolled 180 deg about z from tool0 as in the baseline's camera_link/camera_depth_frame chain
     (optical x = -tool x, y = -tool y, z = tool z). -->
<robot name="ur5e">
  <material name="ur_grey"><color rgba="0.72 0.72 0.74 1"/></material>
  <material name="ur_blue"><color rgba="0.16 0.24 0.38 1"/></material>
  <material name="camera_black"><color rgba="0.15 0.15 0.16 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0.035" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.11"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="0 0 0.035" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.11"/></geometry></collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.1625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <link name="shoulder_link">
    <visual><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <visual><origin xyz="0 -0.065 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.13"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="0 -0.065 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.13"/></geometry></collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <link name="upper_arm_link">
    <visual><origin xyz="0 0 0.135" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="0 0 0.135" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <visual><origin xyz="-0.2125 0 0.138" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.054" length="0.31"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="-0.2125 0 0.138" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.054" length="0.31"/></geometry></collision>
    <visual><origin xyz="-0.425 0 0.11" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="-0.425 0 0.11" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.141592653589793" effort="150"/>
  </joint>
  <link name="forearm_link">
    <visual><origin xyz="0 0 0.015" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="0 0 0.015" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry></collision>
    <visual><origin xyz="-0.196 0 0.007" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.29"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="-0.196 0 0.007" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.29"/></geometry></collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0.1333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <link name="wrist_1_link">
    <visual><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.15"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.15"/></geometry></collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.0997 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <link name="wrist_2_link">
    <visual><origin xyz="0 0 -0.045" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.1"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="0 0 -0.045" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.1"/></geometry></collision>
    <visual><origin xyz="0 0.035 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.045" length="0.07"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="0 0.035 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.045" length="0.07"/></geometry></collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0.0996 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <link name="wrist_3_link">
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry></collision>
  </link>
  <joint name="tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
  <joint name="camera_fixed_joint" type="fixed">
    <parent link="tool0"/>
    <child link="camera_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="camera_link">
    <visual><origin xyz="0 0 0.005" rpy="0 0 0"/><geometry><box size="0.09 0.025 0.03"/></geometry><material name="camera_black"/></visual>
    <collision><origin xyz="0 0 0.005" rpy="0 0 0"/><geometry><box size="0.09 0.025 0.03"/></geometry></collision>
  </link>
  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical"/>
    <origin xyz="0 0 0.02" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="camera_optical"/>
</robot>
