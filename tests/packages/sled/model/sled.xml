<mujoco model="sled_rig">
  <!-- A lab's own one-spring rig (not a copy of a shipped one): a 25 kg sled on a 1.2 m rail,
       ONE coil spring (it pushes as well as pulls) to ONE position servo on the +x side.
       x is along the rail, positive towards the servo. -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <default class="rail">
      <joint type="slide" axis="1 0 0" limited="true" damping="0" armature="0"
             solreflimit="0.03 1.0" solimplimit="0.95 0.99 0.001"/>
      <geom type="box" contype="0" conaffinity="0"/>
    </default>
  </default>
  <worldbody>
    <geom name="rail" type="box" size="0.6 0.03 0.02" pos="0 0 -0.05" contype="0" conaffinity="0"/>
    <body name="sled" pos="0 0 0">
      <inertial pos="0 0 0" mass="25.0" diaginertia="0.1 0.2 0.2"/>
      <joint name="sled_x" class="rail" range="-0.35 0.35" margin="0.02" frictionloss="1.5"/>
      <geom name="sled_body" class="rail" size="0.12 0.1 0.05"/>
      <site name="sled_hook" pos="0.12 0 0.05" size="0.01"/>
    </body>
    <body name="servo" pos="0.52 0 0">
      <inertial pos="0 0 0" mass="2.0" diaginertia="0.004 0.008 0.008"/>
      <joint name="servo_x" class="rail" range="-0.3 0.3" margin="0.02" frictionloss="3.0"/>
      <geom name="servo_carriage" class="rail" size="0.08 0.06 0.03"/>
      <site name="servo_hook" pos="-0.08 0 0.05" size="0.01"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="coil" stiffness="120" springlength="0.32" width="0.005">
      <site site="sled_hook"/>
      <site site="servo_hook"/>
    </spatial>
  </tendon>
  <actuator>
    <general name="servo_force" joint="servo_x" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <general name="sled_stick" joint="sled_x" gaintype="fixed" gainprm="0" biastype="affine"
             biasprm="0 0 0"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0"/>
  </keyframe>
</mujoco>
