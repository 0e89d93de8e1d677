<?xml version="1.0"?>
<robot name="robosimian">
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="60"/>
      <inertia ixx="1.153" ixy="0" ixz="0" iyy="4.7305" iyz="0" izz="5.2585"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.94 0.41 0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.94 0.41 0.25"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.293 0.206 -0.157" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.293 0.206 -0.157" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.293 -0.206 -0.157" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.293 -0.206 -0.157" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.293 -0.206 -0.157" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.293 -0.206 -0.157" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.293 0.206 -0.157" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.293 0.206 -0.157" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </collision>
  </link>
  <link name="limb1_coxa">
    <inertial>
      <origin xyz="0.075 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.00405" ixy="0" ixz="0" iyy="0.00765" iyz="0" izz="0.00765"/>
    </inertial>
    <visual>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.09"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.09"/></geometry>
    </collision>
  </link>
  <joint name="limb1_shoulder_yaw" type="revolute">
    <parent link="torso"/>
    <child link="limb1_coxa"/>
    <origin xyz="0.293 0.206 -0.209" rpy="0 0 0.819955"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb1_hip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>

  </link>
  <joint name="limb1_shoulder_pitch" type="revolute">
    <parent link="limb1_coxa"/>
    <child link="limb1_hip"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.4" upper="1.4" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb1_thigh">
    <inertial>
      <origin xyz="0.19375 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0369714" ixy="0" ixz="0" iyy="0.0369714" iyz="0" izz="0.0050625"/>
    </inertial>
    <visual>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.2875"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.2875"/></geometry>
    </collision>
  </link>
  <joint name="limb1_upper_roll" type="revolute">
    <parent link="limb1_hip"/>
    <child link="limb1_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb1_knee">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>

  </link>
  <joint name="limb1_elbow" type="revolute">
    <parent link="limb1_thigh"/>
    <child link="limb1_knee"/>
    <origin xyz="0.3875 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb1_shin">
    <inertial>
      <origin xyz="0.19375 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0291521" ixy="0" ixz="0" iyy="0.0291521" iyz="0" izz="0.0032"/>
    </inertial>
    <visual>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.2875"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.2875"/></geometry>
    </collision>
  </link>
  <joint name="limb1_lower_roll" type="revolute">
    <parent link="limb1_knee"/>
    <child link="limb1_shin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb1_wrist">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00018" iyz="0" izz="0.00018"/>
    </inertial>

  </link>
  <joint name="limb1_wrist_pitch" type="revolute">
    <parent link="limb1_shin"/>
    <child link="limb1_wrist"/>
    <origin xyz="0.3875 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb1_ankle">
    <inertial>
      <origin xyz="0.044 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00142738" ixy="0" ixz="0" iyy="0.00142738" iyz="0" izz="0.00091875"/>
    </inertial>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.035" length="0.088"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.035" length="0.088"/></geometry>
    </collision>
  </link>
  <joint name="limb1_wrist_yaw" type="revolute">
    <parent link="limb1_wrist"/>
    <child link="limb1_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb1_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="limb1_foot_fixed" type="fixed">
    <parent link="limb1_ankle"/>
    <child link="limb1_foot"/>
    <origin xyz="0.088 0 0" rpy="1.5708 -0.750841 -1.5708"/>
  </joint>
  <link name="limb2_coxa">
    <inertial>
      <origin xyz="0.075 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.00405" ixy="0" ixz="0" iyy="0.00765" iyz="0" izz="0.00765"/>
    </inertial>
    <visual>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.09"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.09"/></geometry>
    </collision>
  </link>
  <joint name="limb2_shoulder_yaw" type="revolute">
    <parent link="torso"/>
    <child link="limb2_coxa"/>
    <origin xyz="0.293 -0.206 -0.209" rpy="0 0 -0.819955"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb2_hip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>

  </link>
  <joint name="limb2_shoulder_pitch" type="revolute">
    <parent link="limb2_coxa"/>
    <child link="limb2_hip"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.4" upper="1.4" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb2_thigh">
    <inertial>
      <origin xyz="0.19375 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0369714" ixy="0" ixz="0" iyy="0.0369714" iyz="0" izz="0.0050625"/>
    </inertial>
    <visual>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.2875"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.2875"/></geometry>
    </collision>
  </link>
  <joint name="limb2_upper_roll" type="revolute">
    <parent link="limb2_hip"/>
    <child link="limb2_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb2_knee">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>

  </link>
  <joint name="limb2_elbow" type="revolute">
    <parent link="limb2_thigh"/>
    <child link="limb2_knee"/>
    <origin xyz="0.3875 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb2_shin">
    <inertial>
      <origin xyz="0.19375 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0291521" ixy="0" ixz="0" iyy="0.0291521" iyz="0" izz="0.0032"/>
    </inertial>
    <visual>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.2875"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.2875"/></geometry>
    </collision>
  </link>
  <joint name="limb2_lower_roll" type="revolute">
    <parent link="limb2_knee"/>
    <child link="limb2_shin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb2_wrist">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00018" iyz="0" izz="0.00018"/>
    </inertial>

  </link>
  <joint name="limb2_wrist_pitch" type="revolute">
    <parent link="limb2_shin"/>
    <child link="limb2_wrist"/>
    <origin xyz="0.3875 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb2_ankle">
    <inertial>
      <origin xyz="0.044 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00142738" ixy="0" ixz="0" iyy="0.00142738" iyz="0" izz="0.00091875"/>
    </inertial>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.035" length="0.088"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.035" length="0.088"/></geometry>
    </collision>
  </link>
  <joint name="limb2_wrist_yaw" type="revolute">
    <parent link="limb2_wrist"/>
    <child link="limb2_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb2_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="limb2_foot_fixed" type="fixed">
    <parent link="limb2_ankle"/>
    <child link="limb2_foot"/>
    <origin xyz="0.088 0 0" rpy="-1.5708 -0.750841 1.5708"/>
  </joint>
  <link name="limb3_coxa">
    <inertial>
      <origin xyz="0.075 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.00405" ixy="0" ixz="0" iyy="0.00765" iyz="0" izz="0.00765"/>
    </inertial>
    <visual>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.09"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.09"/></geometry>
    </collision>
  </link>
  <joint name="limb3_shoulder_yaw" type="revolute">
    <parent link="torso"/>
    <child link="limb3_coxa"/>
    <origin xyz="-0.293 -0.206 -0.209" rpy="0 0 -2.32164"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb3_hip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>

  </link>
  <joint name="limb3_shoulder_pitch" type="revolute">
    <parent link="limb3_coxa"/>
    <child link="limb3_hip"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.4" upper="1.4" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb3_thigh">
    <inertial>
      <origin xyz="0.19375 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0369714" ixy="0" ixz="0" iyy="0.0369714" iyz="0" izz="0.0050625"/>
    </inertial>
    <visual>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.2875"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.2875"/></geometry>
    </collision>
  </link>
  <joint name="limb3_upper_roll" type="revolute">
    <parent link="limb3_hip"/>
    <child link="limb3_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb3_knee">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>

  </link>
  <joint name="limb3_elbow" type="revolute">
    <parent link="limb3_thigh"/>
    <child link="limb3_knee"/>
    <origin xyz="0.3875 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb3_shin">
    <inertial>
      <origin xyz="0.19375 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0291521" ixy="0" ixz="0" iyy="0.0291521" iyz="0" izz="0.0032"/>
    </inertial>
    <visual>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.2875"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.2875"/></geometry>
    </collision>
  </link>
  <joint name="limb3_lower_roll" type="revolute">
    <parent link="limb3_knee"/>
    <child link="limb3_shin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb3_wrist">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00018" iyz="0" izz="0.00018"/>
    </inertial>

  </link>
  <joint name="limb3_wrist_pitch" type="revolute">
    <parent link="limb3_shin"/>
    <child link="limb3_wrist"/>
    <origin xyz="0.3875 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb3_ankle">
    <inertial>
      <origin xyz="0.044 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00142738" ixy="0" ixz="0" iyy="0.00142738" iyz="0" izz="0.00091875"/>
    </inertial>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.035" length="0.088"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.035" length="0.088"/></geometry>
    </collision>
  </link>
  <joint name="limb3_wrist_yaw" type="revolute">
    <parent link="limb3_wrist"/>
    <child link="limb3_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb3_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="limb3_foot_fixed" type="fixed">
    <parent link="limb3_ankle"/>
    <child link="limb3_foot"/>
    <origin xyz="0.088 0 0" rpy="-1.5708 0.750841 1.5708"/>
  </joint>
  <link name="limb4_coxa">
    <inertial>
      <origin xyz="0.075 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.00405" ixy="0" ixz="0" iyy="0.00765" iyz="0" izz="0.00765"/>
    </inertial>
    <visual>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.09"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.09 0.09"/></geometry>
    </collision>
  </link>
  <joint name="limb4_shoulder_yaw" type="revolute">
    <parent link="torso"/>
    <child link="limb4_coxa"/>
    <origin xyz="-0.293 0.206 -0.209" rpy="0 0 2.32164"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb4_hip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>

  </link>
  <joint name="limb4_shoulder_pitch" type="revolute">
    <parent link="limb4_coxa"/>
    <child link="limb4_hip"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.4" upper="1.4" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb4_thigh">
    <inertial>
      <origin xyz="0.19375 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0369714" ixy="0" ixz="0" iyy="0.0369714" iyz="0" izz="0.0050625"/>
    </inertial>
    <visual>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.2875"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.2875"/></geometry>
    </collision>
  </link>
  <joint name="limb4_upper_roll" type="revolute">
    <parent link="limb4_hip"/>
    <child link="limb4_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb4_knee">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>

  </link>
  <joint name="limb4_elbow" type="revolute">
    <parent link="limb4_thigh"/>
    <child link="limb4_knee"/>
    <origin xyz="0.3875 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb4_shin">
    <inertial>
      <origin xyz="0.19375 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0291521" ixy="0" ixz="0" iyy="0.0291521" iyz="0" izz="0.0032"/>
    </inertial>
    <visual>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.2875"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.19375 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.2875"/></geometry>
    </collision>
  </link>
  <joint name="limb4_lower_roll" type="revolute">
    <parent link="limb4_knee"/>
    <child link="limb4_shin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb4_wrist">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00018" iyz="0" izz="0.00018"/>
    </inertial>

  </link>
  <joint name="limb4_wrist_pitch" type="revolute">
    <parent link="limb4_shin"/>
    <child link="limb4_wrist"/>
    <origin xyz="0.3875 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb4_ankle">
    <inertial>
      <origin xyz="0.044 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00142738" ixy="0" ixz="0" iyy="0.00142738" iyz="0" izz="0.00091875"/>
    </inertial>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.035" length="0.088"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.035" length="0.088"/></geometry>
    </collision>
  </link>
  <joint name="limb4_wrist_yaw" type="revolute">
    <parent link="limb4_wrist"/>
    <child link="limb4_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="300" velocity="2"/>
    <dynamics damping="1.0" friction="0.1"/>
  </joint>
  <link name="limb4_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="limb4_foot_fixed" type="fixed">
    <parent link="limb4_ankle"/>
    <child link="limb4_foot"/>
    <origin xyz="0.088 0 0" rpy="1.5708 0.750841 -1.5708"/>
  </joint>
</robot>
