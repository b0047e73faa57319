<?xml version="1.0" encoding="utf-8"?>
<!-- A 7-DOF arm with the Panda geometry, written the way vendor files are: right angles to 12 digits,
     one to 5 digits (1.5708, used as written), residues such as 6.12323e-17, meshes, materials, transmissions. -->
<robot name="arm7_vendor" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="white"><color rgba="1 1 1 1"/><texture /></material>
  <link name="base_link">
    <visual><geometry><mesh filename="package://arm7/meshes/visual/link0.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://arm7/meshes/collision/link0.stl"/></geometry></collision>
  </link>
  <link name="link1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://arm7/meshes/visual/link1.dae" scale="0.001 0.001 0.001"/></geometry><material name="white"/></visual>
    <collision><geometry><cylinder radius="0.06" length="0.2"/></geometry></collision>
    <inertial>
      <origin xyz="0.0039 -0.0029 -0.0617" rpy="0 0 0"/>
      <mass value="4.97"/>
      <inertia ixx="0.7034" ixy="-0.000139" ixz="0.00677" iyy="0.7066" iyz="0.0191" izz="0.00911"/>
    </inertial>
  </link>
  <link name="link2">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://arm7/meshes/visual/link2.dae" scale="0.001 0.001 0.001"/></geometry><material name="white"/></visual>
    <collision><geometry><cylinder radius="0.06" length="0.2"/></geometry></collision>
    <inertial>
      <origin xyz="-0.0032 -0.0784 0.0391" rpy="0 0 0"/>
      <mass value="0.646"/>
      <inertia ixx="0.00796" ixy="-0.00393" ixz="0.0102" iyy="0.0281" iyz="0.000704" izz="0.0259"/>
    </inertial>
  </link>
  <link name="link3">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://arm7/meshes/visual/link3.dae" scale="0.001 0.001 0.001"/></geometry><material name="white"/></visual>
    <collision><geometry><cylinder radius="0.06" length="0.2"/></geometry></collision>
    <inertial>
      <origin xyz="0.0272 0.0392 -0.0664" rpy="0 0 0"/>
      <mass value="3.228"/>
      <inertia ixx="0.0372" ixy="-0.00482" ixz="-0.0114" iyy="0.0361" iyz="-0.0128" izz="0.0108"/>
    </inertial>
  </link>
  <link name="link4">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://arm7/meshes/visual/link4.dae" scale="0.001 0.001 0.001"/></geometry><material name="white"/></visual>
    <collision><geometry><cylinder radius="0.06" length="0.2"/></geometry></collision>
    <inertial>
      <origin xyz="-0.0530 0.1044 0.0274" rpy="0 0 0"/>
      <mass value="3.587"/>
      <inertia ixx="0.0259" ixy="0.00777" ixz="-0.00133" iyy="0.0196" iyz="0.00864" izz="0.0283"/>
    </inertial>
  </link>
  <link name="link5">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://arm7/meshes/visual/link5.dae" scale="0.001 0.001 0.001"/></geometry><material name="white"/></visual>
    <collision><geometry><cylinder radius="0.06" length="0.2"/></geometry></collision>
    <inertial>
      <origin xyz="-0.0119 0.0417 -0.1063" rpy="0 0 0"/>
      <mass value="1.225"/>
      <inertia ixx="0.0356" ixy="-0.00211" ixz="-0.00427" iyy="0.0294" iyz="0.000229" izz="0.00863"/>
    </inertial>
  </link>
  <link name="link6">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://arm7/meshes/visual/link6.dae" scale="0.001 0.001 0.001"/></geometry><material name="white"/></visual>
    <collision><geometry><cylinder radius="0.06" length="0.2"/></geometry></collision>
    <inertial>
      <origin xyz="0.0601 -0.0141 -0.0104" rpy="0 0 0"/>
      <mass value="1.666"/>
      <inertia ixx="0.00196" ixy="0.000109" ixz="-0.00116" iyy="0.00431" iyz="0.000341" izz="0.00539"/>
    </inertial>
  </link>
  <link name="link7">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://arm7/meshes/visual/link7.dae" scale="0.001 0.001 0.001"/></geometry><material name="white"/></visual>
    <collision><geometry><cylinder radius="0.06" length="0.2"/></geometry></collision>
    <inertial>
      <origin xyz="0.0105 -0.0043 0.0617" rpy="0 0 0"/>
      <mass value="0.735"/>
      <inertia ixx="0.0125" ixy="-0.000428" ixz="-0.00120" iyy="0.0100" iyz="-0.000741" izz="0.00481"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-2.8673" soft_upper_limit="2.8673"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" lower="-2.8973" upper="2.8973" velocity="2.175"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <transmission name="trans1"><type>transmission_interface/SimpleTransmission</type><joint name="joint1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="motor1"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <joint name="joint2" type="revolute">
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-1.7328" soft_upper_limit="1.7328"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
    <parent link="link1"/>
    <child link="link2"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" lower="-1.7628" upper="1.7628" velocity="2.175"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <transmission name="trans2"><type>transmission_interface/SimpleTransmission</type><joint name="joint2"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="motor2"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <joint name="joint3" type="revolute">
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-2.8673" soft_upper_limit="2.8673"/>
    <origin xyz="0 -0.316 0" rpy="1.57079632679 0 0"/>
    <parent link="link2"/>
    <child link="link3"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" lower="-2.8973" upper="2.8973" velocity="2.175"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <transmission name="trans3"><type>transmission_interface/SimpleTransmission</type><joint name="joint3"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="motor3"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <joint name="joint4" type="revolute">
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-3.0418000000000003" soft_upper_limit="-0.0998"/>
    <origin xyz="0.0825 0 6.12323e-17" rpy="1.5708 0 0"/>
    <parent link="link3"/>
    <child link="link4"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" lower="-3.0718" upper="-0.0698" velocity="2.175"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <transmission name="trans4"><type>transmission_interface/SimpleTransmission</type><joint name="joint4"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="motor4"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <joint name="joint5" type="revolute">
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-2.8673" soft_upper_limit="2.8673"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.57079632679 0 0"/>
    <parent link="link4"/>
    <child link="link5"/>
    <axis xyz="6.12323e-17 0 1"/>
    <limit effort="87" lower="-2.8973" upper="2.8973" velocity="2.61"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <transmission name="trans5"><type>transmission_interface/SimpleTransmission</type><joint name="joint5"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="motor5"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <joint name="joint6" type="revolute">
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="0.012499999999999997" soft_upper_limit="3.7225"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <parent link="link5"/>
    <child link="link6"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" lower="-0.0175" upper="3.7525" velocity="2.61"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <transmission name="trans6"><type>transmission_interface/SimpleTransmission</type><joint name="joint6"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="motor6"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <joint name="joint7" type="revolute">
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-2.8673" soft_upper_limit="2.8673"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 -3.0616e-17"/>
    <parent link="link6"/>
    <child link="link7"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" lower="-2.8973" upper="2.8973" velocity="2.61"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <transmission name="trans7"><type>transmission_interface/SimpleTransmission</type><joint name="joint7"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="motor7"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <link name="flange"/>
  <joint name="flange_joint" type="fixed"><origin xyz="0 0 0.107" rpy="0 0 -0.785398163397"/><parent link="link7"/><child link="flange"/></joint>
  <link name="hand"><inertial><origin xyz="0 0 0.04" rpy="0 0 0"/><mass value="0.73"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/></inertial></link>
  <joint name="hand_joint" type="fixed"><origin xyz="0 0 0" rpy="0 0 0"/><parent link="flange"/><child link="hand"/></joint>
  <gazebo reference="link1"><material>Gazebo/White</material></gazebo>
</robot>
