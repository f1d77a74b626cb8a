<!-- PR2 derived from example-robot-data's pr2_description URDF by scripts/build_pr2_mjcf.py; do not edit by hand. -->
<mujoco model="pr2">
  <compiler meshdir="assets" angle="radian"/>

  <option impratio="10" integrator="implicitfast" cone="elliptic"/>

  <size nkey="2"/>

  <asset>
    <mesh name="base" content_type="model/stl" file="base_v0/base.stl"/>
    <mesh name="caster" content_type="model/stl" file="base_v0/caster.stl"/>
    <mesh name="wheel" content_type="model/stl" file="base_v0/wheel.stl"/>
    <mesh name="torso_lift" content_type="model/stl" file="torso_v0/torso_lift.stl"/>
    <mesh name="head_pan" content_type="model/stl" file="head_v0/head_pan.stl"/>
    <mesh name="head_tilt" content_type="model/stl" file="head_v0/head_tilt.stl"/>
    <mesh name="tilting_hokuyo" content_type="model/stl" file="tilting_laser_v0/tilting_hokuyo.stl"/>
    <mesh name="shoulder_pan" content_type="model/stl" file="shoulder_v0/shoulder_pan.stl"/>
    <mesh name="shoulder_lift" content_type="model/stl" file="shoulder_v0/shoulder_lift.stl"/>
    <mesh name="upper_arm_roll" content_type="model/stl" file="shoulder_v0/upper_arm_roll.stl"/>
    <mesh name="upper_arm" content_type="model/stl" file="upper_arm_v0/upper_arm.stl"/>
    <mesh name="forearm_roll" content_type="model/stl" file="upper_arm_v0/forearm_roll.stl"/>
    <mesh name="elbow_flex" content_type="model/stl" file="upper_arm_v0/elbow_flex.stl"/>
    <mesh name="forearm" content_type="model/stl" file="forearm_v0/forearm.stl"/>
    <mesh name="wrist_flex" content_type="model/stl" file="forearm_v0/wrist_flex.stl"/>
    <mesh name="wrist_roll" content_type="model/stl" file="forearm_v0/wrist_roll.stl"/>
    <mesh name="gripper_palm" content_type="model/stl" file="gripper_v0/gripper_palm.stl"/>
    <mesh name="l_finger" content_type="model/stl" file="gripper_v0/l_finger.stl"/>
    <mesh name="l_finger_tip" content_type="model/stl" file="gripper_v0/l_finger_tip.stl"/>
  </asset>

  <worldbody>
    <body name="base_footprint" gravcomp="1">
      <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
      <joint name="base_x" type="slide" axis="1 0 0"/>
      <joint name="base_y" type="slide" axis="0 1 0"/>
      <joint name="base_yaw"/>
      <geom name="base_footprint_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" rgba="1 1 1 1" density="0"/>
      <body name="base_link" pos="0 0 0.051" gravcomp="1">
        <inertial pos="-0.061 0 0.293" quat="0.973598 0.00176356 -0.228065 -0.00944334" mass="116" diaginertia="6.29388 5.66925 3.04177"/>
        <geom name="base_link_urdf0" pos="4.09395e-16 -1.03338e-19 -1.47105e-15" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="1 1 1 1" density="0" mesh="base"/>
        <geom name="base_link_collision" size="0.334121 0.334121 0.328088" pos="-7.47338e-09 0 0.328088" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
        <body name="base_laser_link" pos="0.275 0 0.252" gravcomp="1">
          <inertial pos="0 0 0" quat="0.707107 0.707107 0 0" mass="0.001" diaginertia="0.0001 0.0001 1e-06"/>
          <geom name="base_laser_link_urdf0" size="0.0005 0.0005 0.0005" type="box" contype="0" conaffinity="0" group="2" rgba="0.8 0 0 1" density="0"/>
        </body>
        <body name="fl_caster_rotation_link" pos="0.2246 0.2246 0.0282" gravcomp="1">
          <inertial pos="0 0 0.07" quat="0.589921 -0.182261 -0.205712 0.759247" mass="3.47308" diaginertia="0.0153925 0.0125446 0.0114568"/>
          <geom name="fl_caster_rotation_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="caster"/>
          <body name="fl_caster_l_wheel_link" pos="0 0.049 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.589921 -0.182261 -0.205712 0.759247" mass="0.44036" diaginertia="0.0153925 0.0125446 0.0114568"/>
            <geom name="fl_caster_l_wheel_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wheel"/>
          </body>
          <body name="fl_caster_r_wheel_link" pos="0 -0.049 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.589921 -0.182261 -0.205712 0.759247" mass="0.44036" diaginertia="0.0153925 0.0125446 0.0114568"/>
            <geom name="fl_caster_r_wheel_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wheel"/>
          </body>
        </body>
        <body name="fr_caster_rotation_link" pos="0.2246 -0.2246 0.0282" gravcomp="1">
          <inertial pos="0 0 0.07" quat="0.589921 -0.182261 -0.205712 0.759247" mass="3.47308" diaginertia="0.0153925 0.0125446 0.0114568"/>
          <geom name="fr_caster_rotation_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="caster"/>
          <body name="fr_caster_l_wheel_link" pos="0 0.049 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.589921 -0.182261 -0.205712 0.759247" mass="0.44036" diaginertia="0.0153925 0.0125446 0.0114568"/>
            <geom name="fr_caster_l_wheel_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wheel"/>
          </body>
          <body name="fr_caster_r_wheel_link" pos="0 -0.049 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.589921 -0.182261 -0.205712 0.759247" mass="0.44036" diaginertia="0.0153925 0.0125446 0.0114568"/>
            <geom name="fr_caster_r_wheel_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wheel"/>
          </body>
        </body>
        <body name="bl_caster_rotation_link" pos="-0.2246 0.2246 0.0282" gravcomp="1">
          <inertial pos="0 0 0.07" quat="0.589921 -0.182261 -0.205712 0.759247" mass="3.47308" diaginertia="0.0153925 0.0125446 0.0114568"/>
          <geom name="bl_caster_rotation_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="caster"/>
          <body name="bl_caster_l_wheel_link" pos="0 0.049 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.589921 -0.182261 -0.205712 0.759247" mass="0.44036" diaginertia="0.0153925 0.0125446 0.0114568"/>
            <geom name="bl_caster_l_wheel_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wheel"/>
          </body>
          <body name="bl_caster_r_wheel_link" pos="0 -0.049 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.589921 -0.182261 -0.205712 0.759247" mass="0.44036" diaginertia="0.0153925 0.0125446 0.0114568"/>
            <geom name="bl_caster_r_wheel_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wheel"/>
          </body>
        </body>
        <body name="br_caster_rotation_link" pos="-0.2246 -0.2246 0.0282" gravcomp="1">
          <inertial pos="0 0 0.07" quat="0.589921 -0.182261 -0.205712 0.759247" mass="3.47308" diaginertia="0.0153925 0.0125446 0.0114568"/>
          <geom name="br_caster_rotation_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="caster"/>
          <body name="br_caster_l_wheel_link" pos="0 0.049 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.589921 -0.182261 -0.205712 0.759247" mass="0.44036" diaginertia="0.0153925 0.0125446 0.0114568"/>
            <geom name="br_caster_l_wheel_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wheel"/>
          </body>
          <body name="br_caster_r_wheel_link" pos="0 -0.049 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.589921 -0.182261 -0.205712 0.759247" mass="0.44036" diaginertia="0.0153925 0.0125446 0.0114568"/>
            <geom name="br_caster_r_wheel_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wheel"/>
          </body>
        </body>
        <body name="torso_lift_link" pos="-0.05 0 0.739675" gravcomp="1">
          <inertial pos="-0.1 0 -0.0885" quat="0.999335 0.00762631 0.0354529 0.00371175" mass="36.248" diaginertia="2.78307 2.51045 0.514581"/>
          <joint name="torso_lift_joint" type="slide" range="0 0.31" actuatorfrcrange="-10000 10000" armature="1" damping="20000"/>
          <geom name="torso_lift_link_urdf0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.9 0.9 0.9 1" density="0" mesh="torso_lift"/>
          <geom name="torso_lift_link_collision" size="0.199605 0.263628 0.410017" pos="-0.0880482 0 -0.0959832" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
          <body name="imu_link" pos="-0.02977 -0.1497 0.164" quat="0 0 1 0" gravcomp="1">
            <inertial pos="0 0 0" quat="0.707107 0.707107 0 0" mass="0.001" diaginertia="0.0001 0.0001 1e-06"/>
            <geom name="imu_link_urdf0" size="0.0005 0.0005 0.0005" type="box" contype="0" conaffinity="0" group="2" rgba="0.8 0 0 1" density="0"/>
          </body>
          <body name="head_pan_link" pos="-0.01707 0 0.38145" gravcomp="1">
            <inertial pos="-0.005717 0.010312 -0.029649" quat="-0.14527 0.703536 0.0770465 0.691373" mass="1.61112" diaginertia="0.00865153 0.00523378 0.00477857"/>
            <joint name="head_pan_joint" range="-3.007 3.007" actuatorfrcrange="-2.645 2.645" armature="0.01" damping="1"/>
            <geom name="head_pan_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0" mesh="head_pan"/>
            <body name="head_tilt_link" pos="0.068 0 0" gravcomp="1">
              <inertial pos="0.041935 0.003569 0.028143" quat="0.538183 -0.126356 -0.109825 0.826034" mass="1.74973" diaginertia="0.0120282 0.0111449 0.00482039"/>
              <joint name="head_tilt_joint" range="-0.471238 1.39626" actuatorfrcrange="-15 15" armature="0.01" damping="1" axis="0 1 0"/>
              <geom name="head_tilt_link_urdf0" pos="2.42861e-16 1.55854e-19 -6.245e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0.8 0 1" density="0" mesh="head_tilt"/>
              <body name="head_plate_frame" pos="0.0232 0 0.0645" gravcomp="1">
                <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                <geom name="head_plate_frame_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0"/>
                <body name="sensor_mount_link" gravcomp="1">
                  <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.05" diaginertia="0.004 0.004 0.004"/>
                  <geom name="sensor_mount_link_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0"/>
                  <body name="high_def_frame" pos="0 -0.109 0.035" gravcomp="1">
                    <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                    <geom name="high_def_frame_urdf0" size="0.02 0.02 0.02" pos="-0.02 0 0" type="box" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0"/>
                    <body name="high_def_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1">
                      <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                      <geom name="high_def_optical_frame_urdf0" size="0.02 0.025" quat="0.707107 0 0 0.707107" type="cylinder" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0"/>
                    </body>
                  </body>
                  <body name="double_stereo_link" pos="0 0 0.003" gravcomp="1">
                    <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.1" diaginertia="0.004 0.004 0.004"/>
                    <geom name="double_stereo_link_urdf0" size="0.01 0.06 0.025" pos="-0.01 0 0.025" type="box" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0"/>
                    <body name="wide_stereo_link" pos="0 0.03 0.0305" gravcomp="1">
                      <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                      <geom name="wide_stereo_link_urdf0" size="0.0005 0.0005 0.0005" type="box" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0"/>
                      <body name="wide_stereo_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1"/>
                      <body name="wide_stereo_gazebo_l_stereo_camera_frame" gravcomp="1">
                        <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                        <geom name="wide_stereo_gazebo_l_stereo_camera_frame_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" density="0"/>
                        <body name="wide_stereo_gazebo_l_stereo_camera_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1"/>
                        <body name="wide_stereo_gazebo_r_stereo_camera_frame" pos="0 -0.09 0" gravcomp="1">
                          <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                          <geom name="wide_stereo_gazebo_r_stereo_camera_frame_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" density="0"/>
                          <body name="wide_stereo_gazebo_r_stereo_camera_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1"/>
                        </body>
                      </body>
                    </body>
                    <body name="narrow_stereo_link" pos="0 0.06 0.0305" gravcomp="1">
                      <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                      <geom name="narrow_stereo_link_urdf0" size="0.0005 0.0005 0.0005" type="box" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0"/>
                      <body name="narrow_stereo_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1"/>
                      <body name="narrow_stereo_gazebo_l_stereo_camera_frame" gravcomp="1">
                        <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                        <geom name="narrow_stereo_gazebo_l_stereo_camera_frame_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" density="0"/>
                        <body name="narrow_stereo_gazebo_l_stereo_camera_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1"/>
                        <body name="narrow_stereo_gazebo_r_stereo_camera_frame" pos="0 -0.09 0" gravcomp="1">
                          <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                          <geom name="narrow_stereo_gazebo_r_stereo_camera_frame_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" density="0"/>
                          <body name="narrow_stereo_gazebo_r_stereo_camera_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
          <body name="laser_tilt_mount_link" pos="0.09893 0 0.227" gravcomp="1">
            <inertial pos="-0.03 0 -0.03" quat="0.707107 0.707107 0 0" mass="0.05" diaginertia="0.0001 0.0001 1e-05"/>
            <joint name="laser_tilt_mount_joint" range="-0.7854 1.48353" actuatorfrcrange="-0.65 0.65" armature="0.01" damping="0.008" axis="0 1 0"/>
            <geom name="laser_tilt_mount_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.8 0 0 1" density="0" mesh="tilting_hokuyo"/>
            <body name="laser_tilt_link" pos="0 0 0.03" gravcomp="1">
              <inertial pos="0 0 0" quat="0.707107 0.707107 0 0" mass="0.001" diaginertia="0.0001 0.0001 1e-06"/>
              <geom name="laser_tilt_link_urdf0" size="0.0005 0.0005 0.0005" type="box" contype="0" conaffinity="0" group="2" rgba="0.8 0 0 1" density="0"/>
            </body>
          </body>
          <body name="r_shoulder_pan_link" pos="0 -0.188 0" gravcomp="1">
            <inertial pos="-0.001201 0.024513 -0.098231" quat="0.927482 -0.0876561 0.0740594 -0.355821" mass="25.7993" diaginertia="0.934201 0.837701 0.242033"/>
            <joint name="r_shoulder_pan_joint" range="-2.2854 0.714602" actuatorfrcrange="-30 30" armature="0.1" damping="10"/>
            <geom name="r_shoulder_pan_link_urdf0" pos="-2.42861e-17 -2.37169e-19 5.55112e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0" mesh="shoulder_pan"/>
            <geom name="r_shoulder_pan_link_collision" size="0.177844 0.126953 0.316613" pos="0.050851 8.37441e-05 -0.174658" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
            <body name="r_shoulder_lift_link" pos="0.1 0 0" gravcomp="1">
              <inertial pos="0.02195 -0.02664 -0.03127" quat="0.791779 0.478014 0.238984 0.295762" mass="2.74988" diaginertia="0.0261874 0.0207302 0.0151681"/>
              <joint name="r_shoulder_lift_joint" range="-0.5236 1.3963" actuatorfrcrange="-30 30" armature="0.1" damping="10" axis="0 1 0"/>
              <geom name="r_shoulder_lift_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="shoulder_lift"/>
              <geom name="r_shoulder_lift_link_collision" size="0.124247 0.076389 0.127005" pos="-0.00269686 -0.000306898 0.000370685" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
              <body name="r_upper_arm_roll_link" gravcomp="1">
                <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                <joint name="r_upper_arm_roll_joint" range="-3.9 0.8" actuatorfrcrange="-30 30" armature="0.05" damping="0.1" axis="1 0 0"/>
                <geom name="r_upper_arm_roll_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="upper_arm_roll"/>
                <geom name="r_upper_arm_roll_link_collision" size="0.01075 0.0721781 0.0721781" pos="0.12962 -9.08288e-10 -2.72871e-09" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                <body name="r_upper_arm_link" gravcomp="1">
                  <inertial pos="0.21398 -0.01621 -0.0002" quat="-0.0450196 0.697462 -0.088537 0.709705" mass="6.01769" diaginertia="0.0761385 0.0749307 0.0151327"/>
                  <geom name="r_upper_arm_link_urdf0" pos="-1.60982e-15 8.67362e-19 5.72459e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0.8 0 1" density="0" mesh="upper_arm"/>
                  <geom name="r_upper_arm_link_collision" size="0.268198 0.0841953 0.0762148" pos="0.215722 -0.000182705 -0.00410633" quat="-0.00972705 -0.00504716 -0.696837 0.717146" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                  <body name="r_elbow_flex_link" pos="0.4 0 0" gravcomp="1">
                    <inertial pos="0.01014 0.00032 -0.01211" quat="0.308784 0.646797 0.639077 0.279084" mass="1.90327" diaginertia="0.00441852 0.00396477 0.00308977"/>
                    <joint name="r_elbow_flex_joint" range="-2.3213 0" actuatorfrcrange="-30 30" armature="0.05" damping="1" axis="0 1 0"/>
                    <geom name="r_elbow_flex_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="elbow_flex"/>
                    <geom name="r_elbow_flex_link_collision" size="0.0864012 0.0464139 0.0800748" pos="0.00610502 -0.000552073 8.45728e-05" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                    <body name="r_forearm_roll_link" gravcomp="1">
                      <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                      <joint name="r_forearm_roll_joint" actuatorfrcrange="-30 30" armature="0.01" damping="0.1" axis="1 0 0" limited="false"/>
                      <geom name="r_forearm_roll_link_urdf0" pos="-6.93889e-16 6.50521e-19 -3.1225e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="forearm_roll"/>
                      <geom name="r_forearm_roll_link_collision" size="0.0655 0.0411143 0.0409983" pos="0.041 -4.12563e-05 -1.08122e-05" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                      <body name="r_forearm_link" gravcomp="1">
                        <inertial pos="0.18791 -0.00017 -0.00912" quat="-0.000586585 0.726286 -0.0039687 0.687381" mass="2.57968" diaginertia="0.0166326 0.0150775 0.00360892"/>
                        <geom name="r_forearm_link_urdf0" pos="-1.63758e-15 -1.01644e-19 3.07913e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="forearm"/>
                        <geom name="r_forearm_link_collision" size="0.131314 0.0597965 0.0599003" pos="0.225858 0.000191907 0.00598748" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                        <body name="r_wrist_flex_link" pos="0.321 0 0" gravcomp="1">
                          <inertial pos="-0.00157 0 -0.00075" quat="0.695976 0.696411 -0.12356 0.123942" mass="0.61402" diaginertia="0.000652771 0.000643391 0.000198244"/>
                          <joint name="r_wrist_flex_joint" range="-2.094 0" actuatorfrcrange="-10 10" armature="0.01" damping="0.1" axis="0 1 0"/>
                          <geom name="r_wrist_flex_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="wrist_flex"/>
                          <geom name="r_wrist_flex_link_collision" size="0.0322763 0.0212855 0.0389632" pos="-0.00473254 -4.35986e-05 -0.00154191" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                          <body name="r_wrist_roll_link" gravcomp="1">
                            <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                            <joint name="r_wrist_roll_joint" actuatorfrcrange="-10 10" armature="0.01" damping="0.1" axis="1 0 0" limited="false"/>
                            <geom name="r_wrist_roll_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wrist_roll"/>
                            <body name="r_gripper_palm_link" gravcomp="1">
                              <inertial pos="0.06623 0.00053 -0.00119" quat="-0.0181842 0.706274 0.0160771 0.707523" mass="0.58007" diaginertia="0.000865637 0.000678178 0.000351471"/>
                              <geom name="r_gripper_palm_link_urdf0" pos="-4.57967e-16 -3.98105e-20 -1.89735e-19" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.8 0 0 1" density="0" mesh="gripper_palm"/>
                              <geom name="r_gripper_palm_link_collision" size="0.0479764 0.0504542 0.0242396" pos="0.0774239 0.000188971 4.88128e-06" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                              <site name="r_wrist_ft" size="0.01" group="4"/>
                              <body name="r_gripper_led_frame" pos="0.0513 0 0.0244" gravcomp="1"/>
                              <body name="r_gripper_motor_accelerometer_link" gravcomp="1">
                                <inertial pos="0 0 0" mass="0.001" diaginertia="0.001 0.001 0.001"/>
                                <geom name="r_gripper_motor_accelerometer_link_urdf0" size="0.0005 0.0005 0.0005" type="box" contype="0" conaffinity="0" group="2" density="0"/>
                              </body>
                              <body name="r_gripper_tool_frame" pos="0.18 0 0" gravcomp="1"/>
                              <body name="r_gripper_l_finger_link" pos="0.07691 0.01 0" gravcomp="1">
                                <inertial pos="0.03598 0.0173 -0.00164" quat="0.57444 0.429111 0.518782 0.465562" mass="0.17126" diaginertia="0.00019774 0.000181336 7.66239e-05"/>
                                <joint name="r_gripper_l_finger_joint" range="0 0.548" actuatorfrcrange="-1000 1000" armature="0.002" damping="0.02"/>
                                <geom name="r_gripper_l_finger_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="l_finger"/>
                                <geom name="r_gripper_l_finger_link_collision" size="0.0520279 0.0271807 0.0275499" pos="0.043091 0.0184247 -4.80885e-05" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                                <body name="r_gripper_l_finger_tip_link" pos="0.09137 0.00495 0" gravcomp="1">
                                  <inertial pos="0.00423 0.00284 0" quat="0.249588 0.661594 -0.249588 0.661594" mass="0.04419" diaginertia="1.54177e-05 1.50049e-05 3.23624e-06"/>
                                  <joint name="r_gripper_l_finger_tip_joint" range="0 0.548" actuatorfrcrange="-1000 1000" armature="0.001" damping="0.01" axis="0 0 -1"/>
                                  <geom name="r_gripper_l_finger_tip_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0.8 0 1" density="0" mesh="l_finger_tip"/>
                                  <geom name="r_gripper_l_finger_tip_link_collision" size="0.0177555 0.006 0.0112188" pos="0.0132516 -0.00982123 2.05114e-05" type="box" contype="2" group="3" priority="1" solref="0.004" solimp="0.95 0.99" rgba="0.9 0.4 0.2 0.5"/>
                                  <site name="r_gripper_l_finger_tip_pad" size="0.0207555 0.009 0.0142188" pos="0.0132516 -0.00982123 2.05114e-05" type="box" group="4"/>
                                </body>
                              </body>
                              <body name="r_gripper_r_finger_link" pos="0.07691 -0.01 0" gravcomp="1">
                                <inertial pos="0.03576 -0.01736 -0.00095" quat="0.474684 0.510909 0.446353 0.560727" mass="0.17389" diaginertia="0.000198903 0.00018134 7.66847e-05"/>
                                <joint name="r_gripper_r_finger_joint" range="0 0.548" actuatorfrcrange="-1000 1000" armature="0.002" damping="0.02" axis="0 0 -1"/>
                                <geom name="r_gripper_r_finger_link_urdf0" quat="0 1 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="l_finger"/>
                                <geom name="r_gripper_r_finger_link_collision" size="0.0520279 0.0271807 0.0275499" pos="0.043091 -0.0184247 4.80885e-05" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                                <body name="r_gripper_r_finger_tip_link" pos="0.09137 -0.00495 0" gravcomp="1">
                                  <inertial pos="0.00423 -0.00284 0" quat="-0.249588 0.661594 0.249588 0.661594" mass="0.04419" diaginertia="1.54177e-05 1.50049e-05 3.23624e-06"/>
                                  <joint name="r_gripper_r_finger_tip_joint" range="0 0.548" actuatorfrcrange="-1000 1000" armature="0.001" damping="0.01"/>
                                  <geom name="r_gripper_r_finger_tip_link_urdf0" quat="0 1 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0.8 0 1" density="0" mesh="l_finger_tip"/>
                                  <geom name="r_gripper_r_finger_tip_link_collision" size="0.0177555 0.006 0.0112188" pos="0.0132516 0.00982123 -2.05114e-05" type="box" contype="2" group="3" priority="1" solref="0.004" solimp="0.95 0.99" rgba="0.9 0.4 0.2 0.5"/>
                                  <site name="r_gripper_r_finger_tip_pad" size="0.0207555 0.009 0.0142188" pos="0.0132516 0.00982123 -2.05114e-05" type="box" group="4"/>
                                  <body name="r_gripper_l_finger_tip_frame" gravcomp="1"/>
                                </body>
                              </body>
                              <body name="r_gripper_l_parallel_link" pos="0.05891 0.031 0" gravcomp="1">
                                <inertial pos="0.03598 0.0173 -0.00164" quat="0.57444 0.429111 0.518782 0.465562" mass="0.17126" diaginertia="0.00019774 0.000181336 7.66239e-05"/>
                              </body>
                              <body name="r_gripper_r_parallel_link" pos="0.05891 -0.031 0" gravcomp="1">
                                <inertial pos="0.03576 -0.01736 -0.00095" quat="0.474684 0.510909 0.446353 0.560727" mass="0.17389" diaginertia="0.000198903 0.00018134 7.66847e-05"/>
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                      <body name="r_forearm_cam_frame" pos="0.135 0 0.044" quat="0.679288 0.679288 -0.196387 0.196387" gravcomp="1">
                        <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                        <geom name="r_forearm_cam_frame_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" density="0"/>
                        <body name="r_forearm_cam_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
          <body name="l_shoulder_pan_link" pos="0 0.188 0" gravcomp="1">
            <inertial pos="-0.001201 0.024513 -0.098231" quat="0.927482 -0.0876561 0.0740594 -0.355821" mass="25.7993" diaginertia="0.934201 0.837701 0.242033"/>
            <joint name="l_shoulder_pan_joint" range="-0.714602 2.2854" actuatorfrcrange="-30 30" armature="0.1" damping="10"/>
            <geom name="l_shoulder_pan_link_urdf0" pos="-2.42861e-17 -2.37169e-19 5.55112e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0 0.8 1" density="0" mesh="shoulder_pan"/>
            <geom name="l_shoulder_pan_link_collision" size="0.177844 0.126953 0.316613" pos="0.050851 8.37441e-05 -0.174658" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
            <body name="l_shoulder_lift_link" pos="0.1 0 0" gravcomp="1">
              <inertial pos="0.02195 -0.02664 -0.03127" quat="0.791779 0.478014 0.238984 0.295762" mass="2.74988" diaginertia="0.0261874 0.0207302 0.0151681"/>
              <joint name="l_shoulder_lift_joint" range="-0.5236 1.3963" actuatorfrcrange="-30 30" armature="0.1" damping="10" axis="0 1 0"/>
              <geom name="l_shoulder_lift_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="shoulder_lift"/>
              <geom name="l_shoulder_lift_link_collision" size="0.124247 0.076389 0.127005" pos="-0.00269686 -0.000306898 0.000370685" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
              <body name="l_upper_arm_roll_link" gravcomp="1">
                <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                <joint name="l_upper_arm_roll_joint" range="-0.8 3.9" actuatorfrcrange="-30 30" armature="0.05" damping="0.1" axis="1 0 0"/>
                <geom name="l_upper_arm_roll_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="upper_arm_roll"/>
                <geom name="l_upper_arm_roll_link_collision" size="0.01075 0.0721781 0.0721781" pos="0.12962 -9.08288e-10 -2.72871e-09" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                <body name="l_upper_arm_link" gravcomp="1">
                  <inertial pos="0.21405 0.01658 -0.00057" quat="-0.0909011 0.708675 -0.0516381 0.697746" mass="6.01769" diaginertia="0.0760697 0.0748821 0.0151071"/>
                  <geom name="l_upper_arm_link_urdf0" pos="-1.60982e-15 8.67362e-19 5.72459e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0.8 0 1" density="0" mesh="upper_arm"/>
                  <geom name="l_upper_arm_link_collision" size="0.268198 0.0841953 0.0762148" pos="0.215722 -0.000182705 -0.00410633" quat="-0.00972705 -0.00504716 -0.696837 0.717146" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                  <body name="l_elbow_flex_link" pos="0.4 0 0" gravcomp="1">
                    <inertial pos="0.01014 0.00032 -0.01211" quat="0.308784 0.646797 0.639077 0.279084" mass="1.90327" diaginertia="0.00441852 0.00396477 0.00308977"/>
                    <joint name="l_elbow_flex_joint" range="-2.3213 0" actuatorfrcrange="-30 30" armature="0.05" damping="1" axis="0 1 0"/>
                    <geom name="l_elbow_flex_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="elbow_flex"/>
                    <geom name="l_elbow_flex_link_collision" size="0.0864012 0.0464139 0.0800748" pos="0.00610502 -0.000552073 8.45728e-05" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                    <body name="l_forearm_roll_link" gravcomp="1">
                      <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                      <joint name="l_forearm_roll_joint" actuatorfrcrange="-30 30" armature="0.01" damping="0.1" axis="1 0 0" limited="false"/>
                      <geom name="l_forearm_roll_link_urdf0" pos="-6.93889e-16 6.50521e-19 -3.1225e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="forearm_roll"/>
                      <geom name="l_forearm_roll_link_collision" size="0.0655 0.0411143 0.0409983" pos="0.041 -4.12563e-05 -1.08122e-05" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                      <body name="l_forearm_link" gravcomp="1">
                        <inertial pos="0.18791 -0.00017 -0.00912" quat="-0.000586585 0.726286 -0.0039687 0.687381" mass="2.57968" diaginertia="0.0166326 0.0150775 0.00360892"/>
                        <geom name="l_forearm_link_urdf0" pos="-1.63758e-15 -1.01644e-19 3.07913e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="forearm"/>
                        <geom name="l_forearm_link_collision" size="0.131314 0.0597965 0.0599003" pos="0.225858 0.000191907 0.00598748" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                        <body name="l_wrist_flex_link" pos="0.321 0 0" gravcomp="1">
                          <inertial pos="-0.00157 0 -0.00075" quat="0.695976 0.696411 -0.12356 0.123942" mass="0.61402" diaginertia="0.000652771 0.000643391 0.000198244"/>
                          <joint name="l_wrist_flex_joint" range="-2.094 0" actuatorfrcrange="-10 10" armature="0.01" damping="0.1" axis="0 1 0"/>
                          <geom name="l_wrist_flex_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="wrist_flex"/>
                          <geom name="l_wrist_flex_link_collision" size="0.0322763 0.0212855 0.0389632" pos="-0.00473254 -4.35986e-05 -0.00154191" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                          <body name="l_wrist_roll_link" gravcomp="1">
                            <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                            <joint name="l_wrist_roll_joint" actuatorfrcrange="-10 10" armature="0.01" damping="0.1" axis="1 0 0" limited="false"/>
                            <geom name="l_wrist_roll_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" density="0" mesh="wrist_roll"/>
                            <body name="l_gripper_palm_link" gravcomp="1">
                              <inertial pos="0.06623 0.00053 -0.00119" quat="-0.0181842 0.706274 0.0160771 0.707523" mass="0.58007" diaginertia="0.000865637 0.000678178 0.000351471"/>
                              <geom name="l_gripper_palm_link_urdf0" pos="-4.57967e-16 -3.98105e-20 -1.89735e-19" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.8 0 0 1" density="0" mesh="gripper_palm"/>
                              <geom name="l_gripper_palm_link_collision" size="0.0479764 0.0504542 0.0242396" pos="0.0774239 0.000188971 4.88128e-06" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                              <site name="l_wrist_ft" size="0.01" group="4"/>
                              <body name="l_gripper_led_frame" pos="0.0513 0 0.0244" gravcomp="1"/>
                              <body name="l_gripper_motor_accelerometer_link" gravcomp="1">
                                <inertial pos="0 0 0" mass="0.001" diaginertia="0.001 0.001 0.001"/>
                                <geom name="l_gripper_motor_accelerometer_link_urdf0" size="0.0005 0.0005 0.0005" type="box" contype="0" conaffinity="0" group="2" density="0"/>
                              </body>
                              <body name="l_gripper_tool_frame" pos="0.18 0 0" gravcomp="1"/>
                              <body name="l_gripper_l_finger_link" pos="0.07691 0.01 0" gravcomp="1">
                                <inertial pos="0.03598 0.0173 -0.00164" quat="0.57444 0.429111 0.518782 0.465562" mass="0.17126" diaginertia="0.00019774 0.000181336 7.66239e-05"/>
                                <joint name="l_gripper_l_finger_joint" range="0 0.548" actuatorfrcrange="-1000 1000" armature="0.002" damping="0.02"/>
                                <geom name="l_gripper_l_finger_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="l_finger"/>
                                <geom name="l_gripper_l_finger_link_collision" size="0.0520279 0.0271807 0.0275499" pos="0.043091 0.0184247 -4.80885e-05" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                                <body name="l_gripper_l_finger_tip_link" pos="0.09137 0.00495 0" gravcomp="1">
                                  <inertial pos="0.00423 0.00284 0" quat="0.249588 0.661594 -0.249588 0.661594" mass="0.04419" diaginertia="1.54177e-05 1.50049e-05 3.23624e-06"/>
                                  <joint name="l_gripper_l_finger_tip_joint" range="0 0.548" actuatorfrcrange="-1000 1000" armature="0.001" damping="0.01" axis="0 0 -1"/>
                                  <geom name="l_gripper_l_finger_tip_link_urdf0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0.8 0 1" density="0" mesh="l_finger_tip"/>
                                  <geom name="l_gripper_l_finger_tip_link_collision" size="0.0177555 0.006 0.0112188" pos="0.0132516 -0.00982123 2.05114e-05" type="box" contype="2" group="3" priority="1" solref="0.004" solimp="0.95 0.99" rgba="0.9 0.4 0.2 0.5"/>
                                  <site name="l_gripper_l_finger_tip_pad" size="0.0207555 0.009 0.0142188" pos="0.0132516 -0.00982123 2.05114e-05" type="box" group="4"/>
                                </body>
                              </body>
                              <body name="l_gripper_r_finger_link" pos="0.07691 -0.01 0" gravcomp="1">
                                <inertial pos="0.03576 -0.01736 -0.00095" quat="0.474684 0.510909 0.446353 0.560727" mass="0.17389" diaginertia="0.000198903 0.00018134 7.66847e-05"/>
                                <joint name="l_gripper_r_finger_joint" range="0 0.548" actuatorfrcrange="-1000 1000" armature="0.002" damping="0.02" axis="0 0 -1"/>
                                <geom name="l_gripper_r_finger_link_urdf0" quat="0 1 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0.7 0.7 0.7 1" density="0" mesh="l_finger"/>
                                <geom name="l_gripper_r_finger_link_collision" size="0.0520279 0.0271807 0.0275499" pos="0.043091 -0.0184247 4.80885e-05" type="box" contype="2" group="3" rgba="0.9 0.4 0.2 0.5"/>
                                <body name="l_gripper_r_finger_tip_link" pos="0.09137 -0.00495 0" gravcomp="1">
                                  <inertial pos="0.00423 -0.00284 0" quat="-0.249588 0.661594 0.249588 0.661594" mass="0.04419" diaginertia="1.54177e-05 1.50049e-05 3.23624e-06"/>
                                  <joint name="l_gripper_r_finger_tip_joint" range="0 0.548" actuatorfrcrange="-1000 1000" armature="0.001" damping="0.01"/>
                                  <geom name="l_gripper_r_finger_tip_link_urdf0" quat="0 1 0 0" type="mesh" contype="0" conaffinity="0" group="2" rgba="0 0.8 0 1" density="0" mesh="l_finger_tip"/>
                                  <geom name="l_gripper_r_finger_tip_link_collision" size="0.0177555 0.006 0.0112188" pos="0.0132516 0.00982123 -2.05114e-05" type="box" contype="2" group="3" priority="1" solref="0.004" solimp="0.95 0.99" rgba="0.9 0.4 0.2 0.5"/>
                                  <site name="l_gripper_r_finger_tip_pad" size="0.0207555 0.009 0.0142188" pos="0.0132516 0.00982123 -2.05114e-05" type="box" group="4"/>
                                  <body name="l_gripper_l_finger_tip_frame" gravcomp="1"/>
                                </body>
                              </body>
                              <body name="l_gripper_l_parallel_link" pos="0.05891 0.031 0" gravcomp="1">
                                <inertial pos="0.03598 0.0173 -0.00164" quat="0.57444 0.429111 0.518782 0.465562" mass="0.17126" diaginertia="0.00019774 0.000181336 7.66239e-05"/>
                              </body>
                              <body name="l_gripper_r_parallel_link" pos="0.05891 -0.031 0" gravcomp="1">
                                <inertial pos="0.03576 -0.01736 -0.00095" quat="0.474684 0.510909 0.446353 0.560727" mass="0.17389" diaginertia="0.000198903 0.00018134 7.66847e-05"/>
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                      <body name="l_forearm_cam_frame" pos="0.135 0 0.044" quat="0.679288 -0.679288 -0.196387 -0.196387" gravcomp="1">
                        <inertial pos="0 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                        <geom name="l_forearm_cam_frame_urdf0" size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="2" density="0"/>
                        <body name="l_forearm_cam_optical_frame" quat="0.5 -0.5 0.5 -0.5" gravcomp="1"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="l_gripper" springlength="0">
      <joint joint="l_gripper_l_finger_joint" coef="0.5"/>
      <joint joint="l_gripper_r_finger_joint" coef="0.5"/>
    </fixed>
    <fixed name="r_gripper" springlength="0">
      <joint joint="r_gripper_l_finger_joint" coef="0.5"/>
      <joint joint="r_gripper_r_finger_joint" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="r_gripper_r_finger_joint" joint2="r_gripper_l_finger_joint" solref="0.004" solimp="0.95 0.99"/>
    <joint joint1="r_gripper_l_finger_tip_joint" joint2="r_gripper_l_finger_joint" solref="0.004" solimp="0.95 0.99"/>
    <joint joint1="r_gripper_r_finger_tip_joint" joint2="r_gripper_l_finger_joint" solref="0.004" solimp="0.95 0.99"/>
    <joint joint1="l_gripper_r_finger_joint" joint2="l_gripper_l_finger_joint" solref="0.004" solimp="0.95 0.99"/>
    <joint joint1="l_gripper_l_finger_tip_joint" joint2="l_gripper_l_finger_joint" solref="0.004" solimp="0.95 0.99"/>
    <joint joint1="l_gripper_r_finger_tip_joint" joint2="l_gripper_l_finger_joint" solref="0.004" solimp="0.95 0.99"/>
  </equality>

  <actuator>
    <general name="base_x" joint="base_x" ctrlrange="-2 2" forcerange="-1000 1000" input="vel" biastype="affine" gainprm="30000" biasprm="0 0 -30000"/>
    <general name="base_y" joint="base_y" ctrlrange="-2 2" forcerange="-1000 1000" input="vel" biastype="affine" gainprm="30000" biasprm="0 0 -30000"/>
    <general name="base_yaw" joint="base_yaw" ctrlrange="-2 2" forcerange="-500 500" input="vel" biastype="affine" gainprm="2000" biasprm="0 0 -2000"/>
    <general name="torso_lift" joint="torso_lift_joint" ctrlrange="0 0.31" forcerange="-10000 10000" input="pos" biastype="affine" gainprm="30000" biasprm="0 -30000 -3000"/>
    <general name="head_pan" joint="head_pan_joint" ctrlrange="-3.007 3.007" forcerange="-10 10" input="pos" biastype="affine" gainprm="50" biasprm="0 -50 -5"/>
    <general name="head_tilt" joint="head_tilt_joint" ctrlrange="-0.471238 1.39626" forcerange="-10 10" input="pos" biastype="affine" gainprm="50" biasprm="0 -50 -5"/>
    <general name="laser_tilt_mount" joint="laser_tilt_mount_joint" ctrlrange="-0.7854 1.48353" forcerange="-1 1" input="pos" biastype="affine" gainprm="5" biasprm="0 -5 -0.5"/>
    <general name="l_shoulder_pan" joint="l_shoulder_pan_joint" ctrlrange="-0.714602 2.2854" forcerange="-30 30" input="pos" biastype="affine" gainprm="2000" biasprm="0 -2000 -100"/>
    <general name="l_shoulder_lift" joint="l_shoulder_lift_joint" ctrlrange="-0.5236 1.3963" forcerange="-30 30" input="pos" biastype="affine" gainprm="2000" biasprm="0 -2000 -100"/>
    <general name="l_upper_arm_roll" joint="l_upper_arm_roll_joint" ctrlrange="-0.8 3.9" forcerange="-30 30" input="pos" biastype="affine" gainprm="1000" biasprm="0 -1000 -50"/>
    <general name="l_elbow_flex" joint="l_elbow_flex_joint" ctrlrange="-2.3213 0" forcerange="-30 30" input="pos" biastype="affine" gainprm="1000" biasprm="0 -1000 -50"/>
    <general name="l_forearm_roll" joint="l_forearm_roll_joint" ctrllimited="false" forcerange="-30 30" input="pos" biastype="affine" gainprm="300" biasprm="0 -300 -10"/>
    <general name="l_wrist_flex" joint="l_wrist_flex_joint" ctrlrange="-2.094 0" forcerange="-10 10" input="pos" biastype="affine" gainprm="300" biasprm="0 -300 -10"/>
    <general name="l_wrist_roll" joint="l_wrist_roll_joint" ctrllimited="false" forcerange="-10 10" input="pos" biastype="affine" gainprm="300" biasprm="0 -300 -10"/>
    <general name="l_gripper" tendon="l_gripper" ctrlrange="-0.1 0.548" forcerange="-10 10" input="pos" biastype="affine" gainprm="200" biasprm="0 -200 -2"/>
    <general name="r_shoulder_pan" joint="r_shoulder_pan_joint" ctrlrange="-2.2854 0.714602" forcerange="-30 30" input="pos" biastype="affine" gainprm="2000" biasprm="0 -2000 -100"/>
    <general name="r_shoulder_lift" joint="r_shoulder_lift_joint" ctrlrange="-0.5236 1.3963" forcerange="-30 30" input="pos" biastype="affine" gainprm="2000" biasprm="0 -2000 -100"/>
    <general name="r_upper_arm_roll" joint="r_upper_arm_roll_joint" ctrlrange="-3.9 0.8" forcerange="-30 30" input="pos" biastype="affine" gainprm="1000" biasprm="0 -1000 -50"/>
    <general name="r_elbow_flex" joint="r_elbow_flex_joint" ctrlrange="-2.3213 0" forcerange="-30 30" input="pos" biastype="affine" gainprm="1000" biasprm="0 -1000 -50"/>
    <general name="r_forearm_roll" joint="r_forearm_roll_joint" ctrllimited="false" forcerange="-30 30" input="pos" biastype="affine" gainprm="300" biasprm="0 -300 -10"/>
    <general name="r_wrist_flex" joint="r_wrist_flex_joint" ctrlrange="-2.094 0" forcerange="-10 10" input="pos" biastype="affine" gainprm="300" biasprm="0 -300 -10"/>
    <general name="r_wrist_roll" joint="r_wrist_roll_joint" ctrllimited="false" forcerange="-10 10" input="pos" biastype="affine" gainprm="300" biasprm="0 -300 -10"/>
    <general name="r_gripper" tendon="r_gripper" ctrlrange="-0.1 0.548" forcerange="-10 10" input="pos" biastype="affine" gainprm="200" biasprm="0 -200 -2"/>
  </actuator>

  <sensor>
    <force site="l_wrist_ft" name="l_wrist_force"/>
    <torque site="l_wrist_ft" name="l_wrist_torque"/>
    <force site="r_wrist_ft" name="r_wrist_force"/>
    <torque site="r_wrist_ft" name="r_wrist_torque"/>
    <touch site="l_gripper_l_finger_tip_pad" name="l_gripper_l_finger_tip_touch"/>
    <touch site="l_gripper_r_finger_tip_pad" name="l_gripper_r_finger_tip_touch"/>
    <touch site="r_gripper_l_finger_tip_pad" name="r_gripper_l_finger_tip_touch"/>
    <touch site="r_gripper_r_finger_tip_pad" name="r_gripper_r_finger_tip_touch"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0 0.15 0 0 0 -0.3 0 0 -1.2 0 -0.6 0 0.33 0.33 0.33 0.33 0.3 0 0 -1.2 0 -0.6 0 0.33 0.33 0.33 0.33" ctrl="0 0 0 0.15 0 0 0 0.3 0 0 -1.2 0 -0.6 0 0.33 -0.3 0 0 -1.2 0 -0.6 0 0.33"/>
    <key name="tucked" qpos="0 0 0 0 0 0 0 -0.023593 1.10728 -1.55669 -2.12441 -1.4175 -1.8417 0.21436 0.33 0.33 0.33 0.33 0.06024 1.24853 1.78907 -1.68339 -1.73434 -0.0962141 -0.0864407 0.33 0.33 0.33 0.33" ctrl="0 0 0 0 0 0 0 0.06024 1.24853 1.78907 -1.68339 -1.73434 -0.0962141 -0.0864407 0.33 -0.023593 1.10728 -1.55669 -2.12441 -1.4175 -1.8417 0.21436 0.33"/>
  </keyframe>
</mujoco>
