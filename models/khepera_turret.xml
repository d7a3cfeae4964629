<mujoco model="khepera_turret">
  <!-- A two-part Khepera: models/khepera.xml's chassis, wheels and casters with six rim
       light sensors light0..light5 at 68, 43, 13, -13, -43, -68 degrees from the heading
       (khepera.xml's front six), and a turret on top that turns about the chassis' z axis
       on a hinge (position servo `khepera_head_turn`, rad relative to the chassis) carrying
       light6..light9 on its rim at 0, 90, 180, -90 degrees from its own heading. Each
       sensor faces straight out of its rim (the site's z axis). Frame: x forward, y left,
       z up; origin at the centre of the chassis cylinder. -->
  <compiler autolimits="true" angle="radian"/>
  <default>
    <default class="khepera">
      <geom group="1" contype="1" conaffinity="1" condim="3" friction="1 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="khepera" pos="0 0 0.018" childclass="khepera">
      <freejoint name="khepera_root"/>
      <geom name="khepera_chassis" type="cylinder" size="0.0275 0.015" mass="0.07"
            rgba="0.85 0.85 0.8 1"/>
      <geom name="khepera_caster_front" type="sphere" pos="0.02 0 -0.015" size="0.003" mass="0.001"
            condim="1" priority="1" friction="0 0 0"/>
      <geom name="khepera_caster_back" type="sphere" pos="-0.02 0 -0.015" size="0.003" mass="0.001"
            condim="1" priority="1" friction="0 0 0"/>
      <site name="light0" pos="0.01030 0.02550 0.006" zaxis="0.37452 0.92722 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light1" pos="0.02011 0.01875 0.006" zaxis="0.73141 0.68194 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light2" pos="0.02680 0.00619 0.006" zaxis="0.97435 0.22505 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light3" pos="0.02680 -0.00619 0.006" zaxis="0.97435 -0.22505 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light4" pos="0.02011 -0.01875 0.006" zaxis="0.73141 -0.68194 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light5" pos="0.01030 -0.02550 0.006" zaxis="0.37452 -0.92722 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="khepera_centre" pos="0 0 0" size="0.001"/>
      <body name="khepera_head" pos="0 0 0.025">
        <joint name="khepera_head_turn" type="hinge" axis="0 0 1" damping="0.0002"/>
        <geom name="khepera_head" type="cylinder" size="0.016 0.01" mass="0.01" rgba="0.2 0.5 0.2 1"/>
        <site name="light6" pos="0.0161 0 0" zaxis="1 0 0" size="0.002" rgba="1 0.8 0 1"/>
        <site name="light7" pos="0 0.0161 0" zaxis="0 1 0" size="0.002" rgba="1 0.8 0 1"/>
        <site name="light8" pos="-0.0161 0 0" zaxis="-1 0 0" size="0.002" rgba="1 0.8 0 1"/>
        <site name="light9" pos="0 -0.0161 0" zaxis="0 -1 0" size="0.002" rgba="1 0.8 0 1"/>
      </body>
      <body name="khepera_wheel_left" pos="0 0.0265 -0.0105">
        <joint name="khepera_wheel_left" type="hinge" axis="0 1 0" damping="0.0001"/>
        <geom type="cylinder" size="0.0075 0.002" zaxis="0 1 0" mass="0.004" friction="1 0.0001 0.0001" rgba="0.1 0.1 0.1 1"/>
      </body>
      <body name="khepera_wheel_right" pos="0 -0.0265 -0.0105">
        <joint name="khepera_wheel_right" type="hinge" axis="0 1 0" damping="0.0001"/>
        <geom type="cylinder" size="0.0075 0.002" zaxis="0 1 0" mass="0.004" friction="1 0.0001 0.0001" rgba="0.1 0.1 0.1 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <velocity name="khepera_wheel_left" joint="khepera_wheel_left" kv="0.004" forcerange="-0.002 0.002" ctrlrange="-40 40"/>
    <velocity name="khepera_wheel_right" joint="khepera_wheel_right" kv="0.004" forcerange="-0.002 0.002" ctrlrange="-40 40"/>
    <position name="khepera_head_turn" joint="khepera_head_turn" kp="0.002"/>
  </actuator>
</mujoco>
