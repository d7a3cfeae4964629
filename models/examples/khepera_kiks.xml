<mujoco model="khepera_kiks">
  <!-- Example of bringing your own robot: the Khepera of models/khepera.xml with the
       light sensors pointing at the KiKS directions (method.md) instead of straight out
       of the rim: 90, 45, 10, -10, -45, -90, 180, 180 degrees from the heading (positive
       to the left), for sensors on the rim at 68, 43, 13, -13, -43, -68, -158, 158
       degrees. Rotating in place, a reading then depends on where a sensor points, so
       the TDOAs give the layout of these directions, not of the rim positions: the two
       rear sensors look the same way and collapse onto each other. -->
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
      <!-- the extension turret on top: it shades rim sensors at grazing light -->
      <geom name="khepera_turret" type="cylinder" pos="0 0 0.02" size="0.02 0.005" mass="0.01"
            rgba="0.2 0.5 0.2 1"/>
      <geom name="khepera_caster_front" type="sphere" pos="0.02 0 -0.015" size="0.003" mass="0.001"
            condim="1" priority="1" friction="0 0 0"/>
      <geom name="khepera_caster_back" type="sphere" pos="-0.02 0 -0.015" size="0.003" mass="0.001"
            condim="1" priority="1" friction="0 0 0"/>
      <site name="light0" pos="0.01030 0.02550 0.006" zaxis="0.00000 1.00000 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light1" pos="0.02011 0.01875 0.006" zaxis="0.70711 0.70711 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light2" pos="0.02680 0.00619 0.006" zaxis="0.98481 0.17365 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light3" pos="0.02680 -0.00619 0.006" zaxis="0.98481 -0.17365 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light4" pos="0.02011 -0.01875 0.006" zaxis="0.70711 -0.70711 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light5" pos="0.01030 -0.02550 0.006" zaxis="0.00000 -1.00000 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light6" pos="-0.02550 -0.01030 0.006" zaxis="-1.00000 0.00000 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="light7" pos="-0.02550 0.01030 0.006" zaxis="-1.00000 0.00000 0" size="0.002" rgba="1 0.8 0 1"/>
      <site name="khepera_centre" pos="0 0 0" size="0.001"/>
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
    <!-- wheel angular velocity, rad/s; force bounded so the robot does not tip -->
    <velocity name="khepera_wheel_left" joint="khepera_wheel_left" kv="0.004" forcerange="-0.002 0.002" ctrlrange="-40 40"/>
    <velocity name="khepera_wheel_right" joint="khepera_wheel_right" kv="0.004" forcerange="-0.002 0.002" ctrlrange="-40 40"/>
  </actuator>
</mujoco>
