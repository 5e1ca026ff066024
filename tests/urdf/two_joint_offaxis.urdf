<?xml version="1.0"?>
<!-- A 2-joint arm whose joint axes are not z, with rotated origins and
     inertial frames, a fixed joint on the path, a revolute side branch held
     at 0 and a body beyond the tip (both lumped), a body rigid with the base
     (dropped), and a continuous joint (no position limit, effort 0: none given). Values arbitrary. -->
<robot name="offaxis">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.1 0 0" rpy="0 0 0.3"/>
  </joint>
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="pedestal_joint" type="fixed">
    <parent link="base"/>
    <child link="pedestal"/>
    <origin xyz="0 0 0.1" rpy="0.1 0 0"/>
  </joint>
  <link name="pedestal">
    <inertial><origin xyz="0 0 0.02"/><mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="pedestal"/>
    <child link="upper"/>
    <origin xyz="0.02 -0.03 0.2" rpy="0.2 -0.4 0.7"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.5" upper="2.0" velocity="3.0" effort="40"/>
    <dynamics damping="0.25"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.15 0.01 -0.02" rpy="0.3 0.2 -0.1"/><mass value="2.0"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="-0.0003" iyy="0.03" iyz="0.0002" izz="0.031"/></inertial>
  </link>
  <joint name="upper_to_mid" type="fixed">
    <parent link="upper"/>
    <child link="mid"/>
    <origin xyz="0.3 0 0.01" rpy="0 0.5 0"/>
  </joint>
  <link name="mid">
    <inertial><origin xyz="0.01 0 0"/><mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0006"/></inertial>
  </link>
  <joint name="side_joint" type="revolute">
    <parent link="upper"/>
    <child link="side"/>
    <origin xyz="0.1 0.05 0" rpy="0 0 1.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <link name="side">
    <inertial><origin xyz="0 0.04 0" rpy="0.5 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="mid"/>
    <child link="fore"/>
    <origin xyz="0.05 0.02 0" rpy="-0.3 0.1 0.2"/>
    <axis xyz="-0.48 0 -0.64"/>
    <limit velocity="5.0" effort="0"/>
  </joint>
  <link name="fore">
    <inertial><origin xyz="0.12 0 0.01" rpy="0 0 0.4"/><mass value="1.2"/>
      <inertia ixx="0.002" ixy="0" ixz="0.0001" iyy="0.012" iyz="0" izz="0.013"/></inertial>
  </link>
  <joint name="fore_to_flange" type="fixed">
    <parent link="fore"/>
    <child link="flange"/>
    <origin xyz="0.25 0 0" rpy="1.5707963267948966 0 0.2"/>
  </joint>
  <link name="flange"/>
  <joint name="flange_to_gripper" type="fixed">
    <parent link="flange"/>
    <child link="gripper"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="gripper">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.5"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/></inertial>
  </link>
  <joint name="finger_joint" type="prismatic">
    <parent link="gripper"/>
    <child link="finger"/>
    <origin xyz="0 0.01 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.2" effort="10"/>
  </joint>
  <link name="finger">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="5e-6"/></inertial>
  </link>
</robot>
