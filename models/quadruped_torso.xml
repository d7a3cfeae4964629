<mujoco model="quadruped_torso">
  <!-- models/quadruped.xml with light sensors on the torso as well as on the head: a
       two-part body (the head moves on the neck and head joints relative to the torso).
       light0..light3 sit on the torso's top edges, front and back, left and right, each
       facing out diagonally (front-left, front-right, back-left, back-right) and 15
       degrees up, so that each is dark when it faces away from the light; light4..light11 are quadruped.xml's light0..light7
       on the head. Everything else is quadruped.xml's (its comment has the details). -->
  <compiler autolimits="true" angle="radian"/>
  <option integrator="implicit"/>
  <default>
    <default class="quadruped">
      <geom group="1" contype="0" conaffinity="0" condim="3" friction="1 0.01 0.001"
            rgba="0.85 0.85 0.88 1"/>
      <joint damping="0.05" armature="0.002"/>
      <position kp="12" forcerange="-4 4"/>
      <default class="foot">
        <geom type="sphere" size="0.013" contype="1" conaffinity="1" friction="1.2 0.01 0.001"
              rgba="0.2 0.2 0.2 1"/>
      </default>
      <default class="upper">
        <geom type="capsule" size="0.013" fromto="0 0 0 0 0 -0.065" mass="0.06"/>
      </default>
      <default class="lower">
        <geom type="capsule" size="0.011" fromto="0 0 0 0 0 -0.065" mass="0.04"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="torso" pos="0 0 0.2" childclass="quadruped">
      <freejoint name="torso_root"/>
      <!-- the torso collides too, so that it could never sink through the terrain -->
      <geom name="torso" type="box" size="0.1 0.055 0.035" mass="0.95" contype="1" conaffinity="1"/>
      <site name="torso_centre" size="0.002"/>
      <site name="light0" pos="0.07 0.055 0.035" zaxis="0.683 0.683 0.2588" size="0.004" rgba="1 0.8 0 1"/>
      <site name="light1" pos="0.07 -0.055 0.035" zaxis="0.683 -0.683 0.2588" size="0.004" rgba="1 0.8 0 1"/>
      <site name="light2" pos="-0.07 0.055 0.035" zaxis="-0.683 0.683 0.2588" size="0.004" rgba="1 0.8 0 1"/>
      <site name="light3" pos="-0.07 -0.055 0.035" zaxis="-0.683 -0.683 0.2588" size="0.004" rgba="1 0.8 0 1"/>

      <body name="leg_fl" pos="0.08 0.06 -0.02">
        <joint name="fl_hip_roll" type="hinge" axis="1 0 0" range="-0.4 0.4"/>
        <joint name="fl_hip_pitch" type="hinge" axis="0 1 0" range="-1.2 1.2"/>
        <geom class="upper"/>
        <body name="leg_fl_lower" pos="0 0 -0.065">
          <joint name="fl_knee" type="hinge" axis="0 1 0" range="-1.8 0.2"/>
          <geom class="lower"/>
          <geom class="foot" name="foot_fl" pos="0 0 -0.065" mass="0.01"/>
        </body>
      </body>
      <body name="leg_fr" pos="0.08 -0.06 -0.02">
        <joint name="fr_hip_roll" type="hinge" axis="1 0 0" range="-0.4 0.4"/>
        <joint name="fr_hip_pitch" type="hinge" axis="0 1 0" range="-1.2 1.2"/>
        <geom class="upper"/>
        <body name="leg_fr_lower" pos="0 0 -0.065">
          <joint name="fr_knee" type="hinge" axis="0 1 0" range="-1.8 0.2"/>
          <geom class="lower"/>
          <geom class="foot" name="foot_fr" pos="0 0 -0.065" mass="0.01"/>
        </body>
      </body>
      <body name="leg_rl" pos="-0.08 0.06 -0.02">
        <joint name="rl_hip_roll" type="hinge" axis="1 0 0" range="-0.4 0.4"/>
        <joint name="rl_hip_pitch" type="hinge" axis="0 1 0" range="-1.2 1.2"/>
        <geom class="upper"/>
        <body name="leg_rl_lower" pos="0 0 -0.065">
          <joint name="rl_knee" type="hinge" axis="0 1 0" range="-0.2 1.8"/>
          <geom class="lower"/>
          <geom class="foot" name="foot_rl" pos="0 0 -0.065" mass="0.01"/>
        </body>
      </body>
      <body name="leg_rr" pos="-0.08 -0.06 -0.02">
        <joint name="rr_hip_roll" type="hinge" axis="1 0 0" range="-0.4 0.4"/>
        <joint name="rr_hip_pitch" type="hinge" axis="0 1 0" range="-1.2 1.2"/>
        <geom class="upper"/>
        <body name="leg_rr_lower" pos="0 0 -0.065">
          <joint name="rr_knee" type="hinge" axis="0 1 0" range="-0.2 1.8"/>
          <geom class="lower"/>
          <geom class="foot" name="foot_rr" pos="0 0 -0.065" mass="0.01"/>
        </body>
      </body>

      <body name="neck" pos="0.09 0 0.03">
        <joint name="neck_tilt" type="hinge" axis="0 1 0" range="-0.4 1.5"/>
        <geom type="capsule" size="0.014" fromto="0 0 0 0.02 0 0.06" mass="0.05"/>
        <body name="head" pos="0.02 0 0.075">
          <joint name="head_pan" type="hinge" axis="0 0 1" range="-1.6 1.6"/>
          <joint name="head_tilt" type="hinge" axis="0 1 0" range="-1.6 0.9"/>
          <geom name="head" type="sphere" pos="0.03 0 0.005" size="0.045" mass="0.12"/>
          <geom name="muzzle" type="box" pos="0.085 0 -0.018" size="0.02 0.022 0.014" mass="0.02"/>
          <geom name="ear_left" type="box" pos="-0.005 0.042 0.03" size="0.012 0.004 0.016" mass="0.005"/>
          <geom name="ear_right" type="box" pos="-0.005 -0.042 0.03" size="0.012 0.004 0.016" mass="0.005"/>
          <site name="light4" pos="0.0483 0.0183 0.0419" zaxis="0.4056 0.4056 0.8192" size="0.004" rgba="1 0.8 0 1"/>
          <site name="light5" pos="0.0483 -0.0183 0.0419" zaxis="0.4056 -0.4056 0.8192" size="0.004" rgba="1 0.8 0 1"/>
          <site name="light6" pos="0.0702 0.0187 0.0128" zaxis="0.8925 0.4162 0.1736" size="0.004" rgba="1 0.8 0 1"/>
          <site name="light7" pos="0.0702 -0.0187 0.0128" zaxis="0.8925 -0.4162 0.1736" size="0.004" rgba="1 0.8 0 1"/>
          <site name="light8" pos="0.0262 0.0433 0.0166" zaxis="-0.0842 0.9623 0.2588" size="0.004" rgba="1 0.8 0 1"/>
          <site name="light9" pos="0.0262 -0.0433 0.0166" zaxis="-0.0842 -0.9623 0.2588" size="0.004" rgba="1 0.8 0 1"/>
          <site name="light10" pos="-0.0018 0.0000 0.0368" zaxis="-0.7071 0.0000 0.7071" size="0.004" rgba="1 0.8 0 1"/>
          <site name="light11" pos="0.0490 0.0000 -0.0358" zaxis="0.4226 0.0000 -0.9063" size="0.004" rgba="1 0.8 0 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position class="quadruped" name="fl_hip_roll" joint="fl_hip_roll"/>
    <position class="quadruped" name="fl_hip_pitch" joint="fl_hip_pitch"/>
    <position class="quadruped" name="fl_knee" joint="fl_knee"/>
    <position class="quadruped" name="fr_hip_roll" joint="fr_hip_roll"/>
    <position class="quadruped" name="fr_hip_pitch" joint="fr_hip_pitch"/>
    <position class="quadruped" name="fr_knee" joint="fr_knee"/>
    <position class="quadruped" name="rl_hip_roll" joint="rl_hip_roll"/>
    <position class="quadruped" name="rl_hip_pitch" joint="rl_hip_pitch"/>
    <position class="quadruped" name="rl_knee" joint="rl_knee"/>
    <position class="quadruped" name="rr_hip_roll" joint="rr_hip_roll"/>
    <position class="quadruped" name="rr_hip_pitch" joint="rr_hip_pitch"/>
    <position class="quadruped" name="rr_knee" joint="rr_knee"/>
    <position class="quadruped" name="neck_tilt" joint="neck_tilt" kp="4"/>
    <position class="quadruped" name="head_pan" joint="head_pan" kp="2"/>
    <position class="quadruped" name="head_tilt" joint="head_tilt" kp="2"/>
  </actuator>
</mujoco>
