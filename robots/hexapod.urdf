<?xml version="1.0"?>
<!-- A hexapod shipped with parloco_gen (robots/; the tests' and parloco_gen.gaits'), written by hand: six legs coxa _|_ femur || tibia around an
     elliptical body. Each hip sits on a fixed mount (merged), the coxa axis is tilted 15 deg
     from the vertical in the leg's radial plane, the femur axis is horizontal and tangential,
     the tibia axis is parallel to it with an offset along it, and left and right legs mirror
     their femur and tibia axes and limits. The middle legs' coxa joints are continuous. An IMU link (no
     moving joint) and a motor link on each femur (two joints) are leaves that are not feet.
     Metres, radians. -->
<robot name="hexapod">
  <link name="body"/>
  <link name="imu_link"/>
  <joint name="imu_fixed" type="fixed">
    <parent link="body"/>
    <child link="imu_link"/>
    <origin xyz="0.01 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="mount_L1"/>
  <link name="coxa_L1"/>
  <link name="femur_L1"/>
  <link name="tibia_L1"/>
  <link name="foot_L1"/>
  <link name="femur_motor_L1"/>
  <joint name="mount_L1_fixed" type="fixed">
    <parent link="body"/>
    <child link="mount_L1"/>
    <origin xyz="0.15588457268119896 0.05999999999999999 -0.01" rpy="0 0 0.5235987755982988"/>
  </joint>
  <joint name="coxa_L1" type="revolute">
    <parent link="mount_L1"/>
    <child link="coxa_L1"/>
    <origin xyz="0 0 0" rpy="0 -0.2617993877991494 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="5"/>
  </joint>
  <joint name="femur_L1" type="revolute">
    <parent link="coxa_L1"/>
    <child link="femur_L1"/>
    <origin xyz="0.05 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.2" effort="10" velocity="5"/>
  </joint>
  <joint name="tibia_L1" type="revolute">
    <parent link="femur_L1"/>
    <child link="tibia_L1"/>
    <origin xyz="0.1 0 0.012" rpy="0 0 -0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="0.3" effort="10" velocity="5"/>
  </joint>
  <joint name="foot_L1_fixed" type="fixed">
    <parent link="tibia_L1"/>
    <child link="foot_L1"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="femur_motor_L1_fixed" type="fixed">
    <parent link="femur_L1"/>
    <child link="femur_motor_L1"/>
    <origin xyz="0.02 0 0.02" rpy="0 0 0"/>
  </joint>
  <link name="mount_L2"/>
  <link name="coxa_L2"/>
  <link name="femur_L2"/>
  <link name="tibia_L2"/>
  <link name="foot_L2"/>
  <link name="femur_motor_L2"/>
  <joint name="mount_L2_fixed" type="fixed">
    <parent link="body"/>
    <child link="mount_L2"/>
    <origin xyz="1.1021821192326179e-17 0.12 -0.01" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="coxa_L2" type="continuous">
    <parent link="mount_L2"/>
    <child link="coxa_L2"/>
    <origin xyz="0 0 0" rpy="0 -0.2617993877991494 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="femur_L2" type="revolute">
    <parent link="coxa_L2"/>
    <child link="femur_L2"/>
    <origin xyz="0.05 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.2" effort="10" velocity="5"/>
  </joint>
  <joint name="tibia_L2" type="revolute">
    <parent link="femur_L2"/>
    <child link="tibia_L2"/>
    <origin xyz="0.1 0 0.012" rpy="0 0 -0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="0.3" effort="10" velocity="5"/>
  </joint>
  <joint name="foot_L2_fixed" type="fixed">
    <parent link="tibia_L2"/>
    <child link="foot_L2"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="femur_motor_L2_fixed" type="fixed">
    <parent link="femur_L2"/>
    <child link="femur_motor_L2"/>
    <origin xyz="0.02 0 0.02" rpy="0 0 0"/>
  </joint>
  <link name="mount_L3"/>
  <link name="coxa_L3"/>
  <link name="femur_L3"/>
  <link name="tibia_L3"/>
  <link name="foot_L3"/>
  <link name="femur_motor_L3"/>
  <joint name="mount_L3_fixed" type="fixed">
    <parent link="body"/>
    <child link="mount_L3"/>
    <origin xyz="-0.15588457268119896 0.05999999999999999 -0.01" rpy="0 0 2.6179938779914944"/>
  </joint>
  <joint name="coxa_L3" type="revolute">
    <parent link="mount_L3"/>
    <child link="coxa_L3"/>
    <origin xyz="0 0 0" rpy="0 -0.2617993877991494 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="5"/>
  </joint>
  <joint name="femur_L3" type="revolute">
    <parent link="coxa_L3"/>
    <child link="femur_L3"/>
    <origin xyz="0.05 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.2" effort="10" velocity="5"/>
  </joint>
  <joint name="tibia_L3" type="revolute">
    <parent link="femur_L3"/>
    <child link="tibia_L3"/>
    <origin xyz="0.1 0 0.012" rpy="0 0 -0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="0.3" effort="10" velocity="5"/>
  </joint>
  <joint name="foot_L3_fixed" type="fixed">
    <parent link="tibia_L3"/>
    <child link="foot_L3"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="femur_motor_L3_fixed" type="fixed">
    <parent link="femur_L3"/>
    <child link="femur_motor_L3"/>
    <origin xyz="0.02 0 0.02" rpy="0 0 0"/>
  </joint>
  <link name="mount_R3"/>
  <link name="coxa_R3"/>
  <link name="femur_R3"/>
  <link name="tibia_R3"/>
  <link name="foot_R3"/>
  <link name="femur_motor_R3"/>
  <joint name="mount_R3_fixed" type="fixed">
    <parent link="body"/>
    <child link="mount_R3"/>
    <origin xyz="-0.15588457268119893 -0.06000000000000001 -0.01" rpy="0 0 3.6651914291880923"/>
  </joint>
  <joint name="coxa_R3" type="revolute">
    <parent link="mount_R3"/>
    <child link="coxa_R3"/>
    <origin xyz="0 0 0" rpy="0 -0.2617993877991494 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="5"/>
  </joint>
  <joint name="femur_R3" type="revolute">
    <parent link="coxa_R3"/>
    <child link="femur_R3"/>
    <origin xyz="0.05 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.2" upper="1.5" effort="10" velocity="5"/>
  </joint>
  <joint name="tibia_R3" type="revolute">
    <parent link="femur_R3"/>
    <child link="tibia_R3"/>
    <origin xyz="0.1 0 0.012" rpy="0 0 -0.4"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.3" upper="2.5" effort="10" velocity="5"/>
  </joint>
  <joint name="foot_R3_fixed" type="fixed">
    <parent link="tibia_R3"/>
    <child link="foot_R3"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="femur_motor_R3_fixed" type="fixed">
    <parent link="femur_R3"/>
    <child link="femur_motor_R3"/>
    <origin xyz="0.02 0 0.02" rpy="0 0 0"/>
  </joint>
  <link name="mount_R2"/>
  <link name="coxa_R2"/>
  <link name="femur_R2"/>
  <link name="tibia_R2"/>
  <link name="foot_R2"/>
  <link name="femur_motor_R2"/>
  <joint name="mount_R2_fixed" type="fixed">
    <parent link="body"/>
    <child link="mount_R2"/>
    <origin xyz="-3.306546357697853e-17 -0.12 -0.01" rpy="0 0 4.71238898038469"/>
  </joint>
  <joint name="coxa_R2" type="continuous">
    <parent link="mount_R2"/>
    <child link="coxa_R2"/>
    <origin xyz="0 0 0" rpy="0 -0.2617993877991494 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="femur_R2" type="revolute">
    <parent link="coxa_R2"/>
    <child link="femur_R2"/>
    <origin xyz="0.05 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.2" upper="1.5" effort="10" velocity="5"/>
  </joint>
  <joint name="tibia_R2" type="revolute">
    <parent link="femur_R2"/>
    <child link="tibia_R2"/>
    <origin xyz="0.1 0 0.012" rpy="0 0 -0.4"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.3" upper="2.5" effort="10" velocity="5"/>
  </joint>
  <joint name="foot_R2_fixed" type="fixed">
    <parent link="tibia_R2"/>
    <child link="foot_R2"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="femur_motor_R2_fixed" type="fixed">
    <parent link="femur_R2"/>
    <child link="femur_motor_R2"/>
    <origin xyz="0.02 0 0.02" rpy="0 0 0"/>
  </joint>
  <link name="mount_R1"/>
  <link name="coxa_R1"/>
  <link name="femur_R1"/>
  <link name="tibia_R1"/>
  <link name="foot_R1"/>
  <link name="femur_motor_R1"/>
  <joint name="mount_R1_fixed" type="fixed">
    <parent link="body"/>
    <child link="mount_R1"/>
    <origin xyz="0.1558845726811989 -0.06000000000000005 -0.01" rpy="0 0 5.759586531581287"/>
  </joint>
  <joint name="coxa_R1" type="revolute">
    <parent link="mount_R1"/>
    <child link="coxa_R1"/>
    <origin xyz="0 0 0" rpy="0 -0.2617993877991494 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="5"/>
  </joint>
  <joint name="femur_R1" type="revolute">
    <parent link="coxa_R1"/>
    <child link="femur_R1"/>
    <origin xyz="0.05 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.2" upper="1.5" effort="10" velocity="5"/>
  </joint>
  <joint name="tibia_R1" type="revolute">
    <parent link="femur_R1"/>
    <child link="tibia_R1"/>
    <origin xyz="0.1 0 0.012" rpy="0 0 -0.4"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.3" upper="2.5" effort="10" velocity="5"/>
  </joint>
  <joint name="foot_R1_fixed" type="fixed">
    <parent link="tibia_R1"/>
    <child link="foot_R1"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="femur_motor_R1_fixed" type="fixed">
    <parent link="femur_R1"/>
    <child link="femur_motor_R1"/>
    <origin xyz="0.02 0 0.02" rpy="0 0 0"/>
  </joint>
</robot>
