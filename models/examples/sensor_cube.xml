<mujoco model="sensor_cube">
  <!-- Example: a 10 cm cube on a free joint with a light sensor at the centre of each
       face (normal = the face's outward normal), moved by free-body-script. -->
  <compiler autolimits="true" angle="degree"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="cube" pos="0 0 0.5">
      <freejoint/>
      <geom type="box" size="0.05 0.05 0.05" group="1"/>
      <site name="light_px" pos="0.0501 0 0" zaxis="1 0 0"/>
      <site name="light_nx" pos="-0.0501 0 0" zaxis="-1 0 0"/>
      <site name="light_py" pos="0 0.0501 0" zaxis="0 1 0"/>
      <site name="light_ny" pos="0 -0.0501 0" zaxis="0 -1 0"/>
      <site name="light_pz" pos="0 0 0.0501" zaxis="0 0 1"/>
      <site name="light_nz" pos="0 0 -0.0501" zaxis="0 0 -1"/>
    </body>
  </worldbody>
</mujoco>
