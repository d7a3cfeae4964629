<mujoco model="arm">
  <!-- Example: a two-link arm on a fixed base (shoulder yaw and pitch, elbow), light
       sensors along both links, driven by the sinusoid behaviour. -->
  <compiler autolimits="true" angle="radian"/>
  <option integrator="implicit"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="arm" pos="0 0 0.1">
      <geom type="cylinder" size="0.05 0.05" group="1"/>
      <body name="upper" pos="0 0 0.05">
        <joint name="shoulder_yaw" type="hinge" axis="0 0 1" damping="0.5"/>
        <joint name="shoulder_pitch" type="hinge" axis="0 1 0" range="-1.2 1.2" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" group="1" mass="0.5"/>
        <site name="light_u1" pos="0.1 0 0.0301" zaxis="0 0 1"/>
        <site name="light_u2" pos="0.2 0.0301 0" zaxis="0 1 0"/>
        <site name="light_u3" pos="0.28 -0.0301 0" zaxis="0 -1 0"/>
        <body name="fore" pos="0.3 0 0">
          <joint name="elbow" type="hinge" axis="0 1 0" range="-2 2" damping="0.3"/>
          <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.025" group="1" mass="0.3"/>
          <site name="light_f1" pos="0.08 0 0.0251" zaxis="0 0 1"/>
          <site name="light_f2" pos="0.16 0.0251 0" zaxis="0 1 0"/>
          <site name="light_f3" pos="0.24 0 -0.0251" zaxis="0 0 -1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="shoulder_yaw" joint="shoulder_yaw" kp="20"/>
    <position name="shoulder_pitch" joint="shoulder_pitch" kp="40" ctrlrange="-1 1"/>
    <position name="elbow" joint="elbow" kp="20" ctrlrange="-1.5 1.5"/>
  </actuator>
</mujoco>
