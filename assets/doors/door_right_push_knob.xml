<!-- written by scripts/build_door_mjcf.py from DoorSpec(width=0.9, height=2.0, thickness=0.04, hinge='right', opening='push', handle_type='knob', handle_height=1.0, lever_length=0.12, handle_backset=0.09, handle_standoff=0.06, unlatch_angle=0.5, handle_max_angle=0.0, handle_spring=1.5, hinge_damping=2.0, hinge_friction=0.5, closing_spring=0.0, leaf_mass=15.0, latch='latched', max_open_angle=1.9, wall_thickness=0.1, wall_half_length=2.5) -->
<mujoco model="door_right_push_latched">
  <compiler angle="radian"/>

  <asset>
    <mesh name="door_bolt_mesh" vertex="-0.006 -0.02 -0.012 -0.006 -0.02 0.012 0.006 -0.02 -0.012 0.006 -0.02 0.012 0.006 0.014 -0.012 0.006 0.014 0.012 -0.006 0.002 -0.012 -0.006 0.002 0.012"/>
  </asset>

  <worldbody>
    <geom name="wall_left" size="0.05 0.995 1.3" pos="0 1.505 1.3" type="box" conaffinity="0" rgba="0.82 0.8 0.74 1"/>
    <geom name="wall_right" size="0.05 0.995 1.3" pos="0 -1.505 1.3" type="box" conaffinity="0" rgba="0.82 0.8 0.74 1"/>
    <geom name="wall_top" size="0.05 0.51 0.27" pos="0 0 2.33" type="box" conaffinity="0" rgba="0.82 0.8 0.74 1"/>
    <geom name="frame_jamb_left" size="0.055 0.03 1.03" pos="0 0.48 1.03" type="box" conaffinity="0" rgba="0.45 0.42 0.4 1"/>
    <geom name="frame_jamb_right" size="0.055 0.03 1.03" pos="0 -0.48 1.03" type="box" conaffinity="0" rgba="0.45 0.42 0.4 1"/>
    <geom name="frame_header" size="0.055 0.45 0.03" pos="0 0 2.03" type="box" conaffinity="0" rgba="0.45 0.42 0.4 1"/>
    <geom name="frame_strike" size="0.005 0.01 0.02" pos="0.0425 0.46 0.94" type="box" conaffinity="4" condim="1" solref="0.004" solimp="0.99 0.999" rgba="0.7 0.7 0.72 1"/>
    <light pos="-2 0 3" dir="0.447214 0 -0.894427"/>
    <body name="door_leaf" pos="0.05 -0.45 0">
      <joint name="door_hinge" solreflimit="0.004" range="0 1.9" armature="0.05" damping="2" frictionloss="0.5" axis="0 0 -1"/>
      <geom name="door_leaf" size="0.02 0.447 0.9925" pos="-0.02 0.45 1.0025" type="box" conaffinity="0" rgba="0.62 0.45 0.3 1" mass="15"/>
      <geom name="door_marker" size="0.0005 0.06 0.06" pos="-0.0405 0.807 1.25" type="box" contype="0" conaffinity="0" rgba="0.05 0.05 0.05 1"/>
      <geom name="door_rose" size="0.03 0.004" pos="-0.044 0.807 1" quat="0.707107 0 0.707107 0" type="cylinder" conaffinity="0" rgba="0.78 0.78 0.8 1" mass="0.01"/>
      <body name="door_handle" pos="-0.1 0.807 1" quat="0 1 0 0">
        <joint name="door_handle" solreflimit="0.004" stiffness="1.5" range="0 0.8" springref="-0.3" armature="0.002" damping="0.05" axis="1 0 0"/>
        <geom name="door_lever_spindle" size="0.009 0.03" pos="0.03 0 0" quat="0.707107 0 -0.707107 0" type="capsule" rgba="0.78 0.78 0.8 1" mass="0.1"/>
        <geom name="door_lever_knob" size="0.02 0.015" pos="-0.0075 0 0" quat="0.707107 0 0.707107 0" type="cylinder" condim="6" friction="1.2 0.02" rgba="0.78 0.78 0.8 1" mass="0.2"/>
      </body>
      <body name="door_bolt" pos="-0.02 0.897 0.94">
        <joint name="door_bolt" type="slide" stiffness="300" range="-0.022 0" springref="0.005" armature="0.01" damping="2" axis="0 1 0"/>
        <geom name="door_bolt" quat="1 0 0 0" type="mesh" contype="4" conaffinity="0" condim="1" solref="0.004" solimp="0.99 0.999" rgba="0.75 0.75 0.78 1" mass="0.05" mesh="door_bolt_mesh"/>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="door_latch" limited="true" range="-1 0.00514286" solreflimit="0.004" springlength="-0.00528571">
      <joint joint="door_bolt" coef="1"/>
      <joint joint="door_handle" coef="0.0342857"/>
    </fixed>
  </tendon>
</mujoco>
