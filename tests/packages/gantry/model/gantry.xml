<mujoco model="gantry_rig">
  <!-- A lab's own two-axis rig (not a copy of a shipped one): a 40 kg raft on an x-y gantry.
       The bridge runs on the frame's x rails and carries the raft's y rail and the y servo,
       so the y coil stays along y wherever the bridge is, and the x coil, from the x servo on
       the frame to the bridge, along x wherever the raft is. ONE coil spring and ONE position
       servo per axis: the x servo on the -x side of the bridge, the y servo on the +y side
       of the raft. Coils push as well as pull. -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <default class="track">
      <joint type="slide" limited="true" damping="0" armature="0"
             solreflimit="0.03 1.0" solimplimit="0.95 0.99 0.001"/>
      <geom type="box" contype="0" conaffinity="0"/>
    </default>
  </default>
  <worldbody>
    <geom name="frame_rail_front" type="box" size="0.8 0.02 0.02" pos="0 -0.7 -0.08"
          contype="0" conaffinity="0"/>
    <geom name="frame_rail_back" type="box" size="0.8 0.02 0.02" pos="0 0.7 -0.08"
          contype="0" conaffinity="0"/>
    <!-- the x servo, on the frame at the bridge's -x side -->
    <body name="x_servo" pos="-0.52 0 0">
      <inertial pos="0 0 0" mass="2.0" diaginertia="0.004 0.008 0.008"/>
      <joint name="x_servo_slide" class="track" axis="1 0 0" range="-0.3 0.3" margin="0.02"
             frictionloss="3.0"/>
      <geom name="x_servo_wagon" class="track" size="0.08 0.06 0.03"/>
      <site name="x_servo_eye" pos="0.08 0 0.05" size="0.01"/>
    </body>
    <!-- the bridge: 6 kg, spans the frame in y, moves along x with the raft -->
    <body name="bridge" pos="0 0 0">
      <inertial pos="0 0 0" mass="6.0" diaginertia="0.5 0.02 0.5"/>
      <joint name="bridge_x" class="track" axis="1 0 0" range="-0.35 0.35" margin="0.02"
             frictionloss="1.5"/>
      <geom name="bridge_beam" class="track" size="0.1 0.7 0.02" pos="0 0 -0.04"/>
      <site name="bridge_eye" pos="-0.1 0 0.05" size="0.01"/>
      <!-- the raft on the bridge's y rail -->
      <body name="raft" pos="0 0 0.02">
        <inertial pos="0 0 0" mass="40.0" diaginertia="0.4 0.4 0.7"/>
        <joint name="raft_y" class="track" axis="0 1 0" range="-0.35 0.35" margin="0.02"
               frictionloss="1.5"/>
        <geom name="raft_deck" class="track" size="0.15 0.1 0.04"/>
        <site name="raft_eye" pos="0 0.1 0.03" size="0.01"/>
      </body>
      <!-- the y servo, on the bridge at the raft's +y side -->
      <body name="y_servo" pos="0 0.52 0.02">
        <inertial pos="0 0 0" mass="2.0" diaginertia="0.008 0.004 0.008"/>
        <joint name="y_servo_slide" class="track" axis="0 1 0" range="-0.3 0.3" margin="0.02"
               frictionloss="3.0"/>
        <geom name="y_servo_wagon" class="track" size="0.06 0.08 0.03"/>
        <site name="y_servo_eye" pos="0 -0.08 0.03" size="0.01"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="x_coil" stiffness="150" springlength="0.32" width="0.005">
      <site site="x_servo_eye"/>
      <site site="bridge_eye"/>
    </spatial>
    <spatial name="y_coil" stiffness="90" springlength="0.32" width="0.005">
      <site site="raft_eye"/>
      <site site="y_servo_eye"/>
    </spatial>
  </tendon>
  <actuator>
    <general name="x_servo_motor" joint="x_servo_slide" dyntype="integrator" gaintype="fixed"
             gainprm="0" biastype="affine" biasprm="0 0 0" forcelimited="true"
             forcerange="-1400 1400"/>
    <general name="y_servo_motor" joint="y_servo_slide" dyntype="integrator" gaintype="fixed"
             gainprm="0" biastype="affine" biasprm="0 0 0" forcelimited="true"
             forcerange="-1400 1400"/>
    <general name="bridge_grip" joint="bridge_x" gaintype="fixed" gainprm="0" biastype="affine"
             biasprm="0 0 0"/>
    <general name="raft_grip" joint="raft_y" gaintype="fixed" gainprm="0" biastype="affine"
             biasprm="0 0 0"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0 0 0"/>
  </keyframe>
</mujoco>
