<?xml version="1.0"?>
<!-- A robot whose three legs are general 3R chains, for the tests: fixed, random-looking joint
     origins (xyz, rpy) and axes (not normalised: a URDF reader must normalise them), no two
     consecutive axes parallel or intersecting, a fixed offset to each foot; joints revolute
     with limits except one continuous joint per leg. Metres, radians. -->
<robot name="general3r">
  <link name="torso"/>
  <link name="leg1_link1"/>
  <link name="leg1_link2"/>
  <link name="leg1_link3"/>
  <link name="leg1_tip"/>
  <joint name="leg1_j1" type="continuous">
    <parent link="torso"/>
    <child link="leg1_link1"/>
    <origin xyz="0.1266 0.0876 -0.1016" rpy="2.19 -0.4743 -1.716"/>
    <axis xyz="0.695 0.412 -0.072"/>
  </joint>
  <joint name="leg1_j2" type="revolute">
    <parent link="leg1_link1"/>
    <child link="leg1_link2"/>
    <origin xyz="0.0549 -0.0506 -0.0228" rpy="-0.5908 0.76 1.0488"/>
    <axis xyz="0.295 0.143 -0.127"/>
    <limit lower="-0.789" upper="0.622" effort="10" velocity="5"/>
  </joint>
  <joint name="leg1_j3" type="revolute">
    <parent link="leg1_link2"/>
    <child link="leg1_link3"/>
    <origin xyz="0.1048 -0.0703 0.0258" rpy="2.436 -1.2917 0.2502"/>
    <axis xyz="-0.051 0.44 -0.747"/>
    <limit lower="-2.205" upper="2.232" effort="10" velocity="5"/>
  </joint>
  <joint name="leg1_tip_fixed" type="fixed">
    <parent link="leg1_link3"/>
    <child link="leg1_tip"/>
    <origin xyz="0.2205 -0.0309 0.0381" rpy="-0.3492 0 0"/>
  </joint>
  <link name="leg2_link1"/>
  <link name="leg2_link2"/>
  <link name="leg2_link3"/>
  <link name="leg2_tip"/>
  <joint name="leg2_j1" type="revolute">
    <parent link="torso"/>
    <child link="leg2_link1"/>
    <origin xyz="-0.0548 -0.0197 -0.0683" rpy="-0.5346 0.3463 -1.9066"/>
    <axis xyz="0.245 -0.354 0.07"/>
    <limit lower="-2.135" upper="1.825" effort="10" velocity="5"/>
  </joint>
  <joint name="leg2_j2" type="continuous">
    <parent link="leg2_link1"/>
    <child link="leg2_link2"/>
    <origin xyz="0.1407 0.0019 -0.0786" rpy="2.4064 -1.2622 -2.3886"/>
    <axis xyz="0.232 -0.22 -0.319"/>
  </joint>
  <joint name="leg2_j3" type="revolute">
    <parent link="leg2_link2"/>
    <child link="leg2_link3"/>
    <origin xyz="0.0533 0.0607 -0.0618" rpy="2.2038 -0.9525 -0.3738"/>
    <axis xyz="-0.958 0.767 0.307"/>
    <limit lower="-2.157" upper="2.162" effort="10" velocity="5"/>
  </joint>
  <joint name="leg2_tip_fixed" type="fixed">
    <parent link="leg2_link3"/>
    <child link="leg2_tip"/>
    <origin xyz="0.1289 0.0028 0.0114" rpy="0.6585 0 0"/>
  </joint>
  <link name="leg3_link1"/>
  <link name="leg3_link2"/>
  <link name="leg3_link3"/>
  <link name="leg3_tip"/>
  <joint name="leg3_j1" type="revolute">
    <parent link="torso"/>
    <child link="leg3_link1"/>
    <origin xyz="-0.032 -0.1378 -0.1124" rpy="0.5086 0.6442 2.0912"/>
    <axis xyz="0.451 -0.46 -0.474"/>
    <limit lower="-1.078" upper="1.954" effort="10" velocity="5"/>
  </joint>
  <joint name="leg3_j2" type="revolute">
    <parent link="leg3_link1"/>
    <child link="leg3_link2"/>
    <origin xyz="0.2887 0.0779 -0.0099" rpy="0.795 -0.8426 -2.3496"/>
    <axis xyz="0.087 0.447 -0.096"/>
    <limit lower="-1.625" upper="1.915" effort="10" velocity="5"/>
  </joint>
  <joint name="leg3_j3" type="continuous">
    <parent link="leg3_link2"/>
    <child link="leg3_link3"/>
    <origin xyz="0.0896 0.0543 -0.0306" rpy="1.4591 -1.3256 1.2715"/>
    <axis xyz="-0.002 0.259 0.619"/>
  </joint>
  <joint name="leg3_tip_fixed" type="fixed">
    <parent link="leg3_link3"/>
    <child link="leg3_tip"/>
    <origin xyz="0.1593 0.0389 -0.0166" rpy="0.0648 0 0"/>
  </joint>
</robot>
